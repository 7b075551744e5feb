#include "core/cad/step_reader.h"

#include <BRepBndLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IMeshTools_Parameters.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Message_ProgressIndicator.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <StepRepr_RepresentationItem.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Vertex.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/angles.h"
#include "core/common/field_error.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

// OpenCASCADE's STEP translator and its unit factors are process-wide (StepData_GlobalFactors,
// Interface_Static): one read at a time.
std::mutex& StepMutex() {
  static std::mutex mutex;
  return mutex;
}

// The default messenger prints translation traces on stdout, which would corrupt `--json -`.
void SilenceOcctMessages() {
  static std::once_flag once;
  std::call_once(once, [] { Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream)); });
}

// Lets OCCT's transfer and mesher stop when the request is cancelled or its deadline passes.
class StopIndicator : public Message_ProgressIndicator {
 public:
  explicit StopIndicator(const StopToken& stop) : stop_(stop) {}
  Standard_Boolean UserBreak() override { return stop_.StopRequested(); }
  void Show(const Message_ProgressScope&, const Standard_Boolean) override {}

 private:
  StopToken stop_;
};

absl::Status Error(const std::string& source, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(source, ": ", what));
}

// Millimetres per unit for the names OpenCASCADE reports (SI units spelled out, conversion-based
// units by the name in the file); 0 when unknown.
LengthUnit UnitFromOcctName(const std::string& occt_name) {
  const std::string n = absl::AsciiStrToLower(occt_name);
  struct Known {
    const char* occt;
    const char* name;
    double mm;
  };
  static const Known kKnown[] = {
      {"millimetre", "mm", 1.0},  {"millimeter", "mm", 1.0},  {"mm", "mm", 1.0},          {"centimetre", "cm", 10.0},
      {"centimeter", "cm", 10.0}, {"metre", "m", 1000.0},     {"meter", "m", 1000.0},     {"m", "m", 1000.0},
      {"kilometre", "km", 1e6},   {"micrometre", "um", 1e-3}, {"micrometer", "um", 1e-3}, {"inch", "inch", 25.4},
      {"in", "inch", 25.4},       {"foot", "foot", 304.8},    {"feet", "foot", 304.8},    {"ft", "foot", 304.8},
      {"mil", "mil", 0.0254},     {"thou", "mil", 0.0254},
  };
  for (const Known& k : kKnown) {
    if (n == k.occt) return {k.name, k.mm};
  }
  return {occt_name, 0.0};
}

BoundingBox ShapeBounds(const TopoDS_Shape& shape) {
  Bnd_Box box;
  BRepBndLib::AddOptimal(shape, box, /*useTriangulation=*/Standard_False, /*useShapeTolerance=*/Standard_False);
  BoundingBox out;
  if (box.IsVoid()) return out;
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  out.Add({x0, y0, z0});
  out.Add({x1, y1, z1});
  return out;
}

std::string EntityName(const Handle(XSControl_TransferReader) & transfer, const TopoDS_Shape& shape) {
  if (transfer.IsNull()) return "";
  Handle(Standard_Transient) entity = transfer->EntityFromShapeResult(shape, 1);
  Handle(StepRepr_RepresentationItem) item = Handle(StepRepr_RepresentationItem)::DownCast(entity);
  if (item.IsNull() || item->Name().IsNull()) return "";
  return item->Name()->ToCString();
}

std::string BoxText(const BoundingBox& b) {
  if (b.empty()) return "empty";
  return absl::StrFormat("(%.6g, %.6g, %.6g) - (%.6g, %.6g, %.6g)", b.min.x, b.min.y, b.min.z, b.max.x, b.max.y,
                         b.max.z);
}

Vec3 ToVec3(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

// Builds the soup from the faces' triangulations. Every edge is discretised once by BRepMesh and
// each face holding it has a Poly_PolygonOnTriangulation listing that discretisation's nodes in
// its own node table: node j of edge e becomes one point of the soup for every face (and both
// sides of a seam), and an edge's end nodes become the point of its TopoDS_Vertex.
class SoupBuilder {
 public:
  explicit SoupBuilder(const TopoDS_Shape& shape) {
    TopExp::MapShapes(shape, TopAbs_FACE, faces_);
    TopExp::MapShapes(shape, TopAbs_EDGE, edges_);
    TopExp::MapShapes(shape, TopAbs_VERTEX, vertices_);
    edge_points_.resize(edges_.Extent() + 1);
    vertex_points_.assign(vertices_.Extent() + 1, -1);
  }

  int face_count() const { return faces_.Extent(); }

  void Build(CadTessellation* out) {
    for (int f = 1; f <= faces_.Extent(); ++f) AddFace(f, out);
    out->source.face_count = faces_.Extent();
  }

 private:
  int32_t NewPoint(const Vec3& p) {
    points_->push_back(p);
    return static_cast<int32_t>(points_->size() - 1);
  }

  int32_t VertexPoint(const TopoDS_Vertex& v) {
    const int index = vertices_.FindIndex(v);
    if (index == 0) return NewPoint(ToVec3(BRep_Tool::Pnt(v)));
    if (vertex_points_[index] < 0) vertex_points_[index] = NewPoint(ToVec3(BRep_Tool::Pnt(v)));
    return vertex_points_[index];
  }

  // The edge end nearest to `p` (an edge's polygon may run either way along it).
  int32_t EndPoint(const TopoDS_Edge& edge, const Vec3& p) {
    TopoDS_Vertex first, last;
    TopExp::Vertices(edge, first, last);
    if (first.IsNull() && last.IsNull()) return NewPoint(p);
    if (first.IsNull()) return VertexPoint(last);
    if (last.IsNull()) return VertexPoint(first);
    const double d_first = Norm(ToVec3(BRep_Tool::Pnt(first)) - p);
    const double d_last = Norm(ToVec3(BRep_Tool::Pnt(last)) - p);
    return VertexPoint(d_first <= d_last ? first : last);
  }

  void MapEdge(const TopoDS_Edge& edge, const Handle(Poly_Triangulation) & tri, const TopLoc_Location& loc,
               const gp_Trsf& trsf, std::vector<int32_t>* local) {
    const Handle(Poly_PolygonOnTriangulation)& poly = BRep_Tool::PolygonOnTriangulation(edge, tri, loc);
    if (poly.IsNull()) return;
    const int e = edges_.FindIndex(edge);
    if (e == 0) return;
    const int n = poly->NbNodes();
    auto node_pos = [&](int j) { return ToVec3(tri->Node(poly->Node(j)).Transformed(trsf)); };
    for (int j = 1; j <= n; ++j) {
      if (poly->Node(j) < 1 || poly->Node(j) > tri->NbNodes()) return;  // a broken polygon: weld by position
    }
    std::vector<int32_t>& ids = edge_points_[e];
    const bool degenerated = BRep_Tool::Degenerated(edge);
    if (ids.empty()) {
      ids.resize(n);
      for (int j = 1; j <= n; ++j) {
        int32_t& slot = (*local)[poly->Node(j)];
        if (degenerated || j == 1 || j == n) {
          ids[j - 1] = EndPoint(edge, node_pos(j));
        } else {
          ids[j - 1] = slot >= 0 ? slot : NewPoint(node_pos(j));
        }
        slot = ids[j - 1];
      }
      return;
    }
    if (static_cast<int>(ids.size()) != n) return;  // discretised differently: weld by position
    // Same nodes, maybe listed the other way: the orientation whose first node is nearer wins.
    const Vec3 first = (*points_)[ids.front()];
    const bool reversed = Norm(node_pos(1) - first) > Norm(node_pos(n) - first);
    for (int j = 1; j <= n; ++j) (*local)[poly->Node(j)] = ids[reversed ? n - j : j - 1];
  }

  void AddFace(int f, CadTessellation* out) {
    points_ = &out->soup.points;
    const TopoDS_Face& face = TopoDS::Face(faces_(f));
    TopLoc_Location loc;
    const Handle(Poly_Triangulation)& tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
      out->source.faces_without_triangles.push_back(f - 1);
      return;
    }
    const gp_Trsf trsf = loc.Transformation();
    std::vector<int32_t> local(tri->NbNodes() + 1, -1);
    for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
      MapEdge(TopoDS::Edge(ex.Current()), tri, loc, trsf, &local);
    }
    for (int k = 1; k <= tri->NbNodes(); ++k) {
      if (local[k] < 0) local[k] = NewPoint(ToVec3(tri->Node(k).Transformed(trsf)));
    }
    // The triangulation follows the surface's parametrisation; a reversed face's outward side is
    // the other one.
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int a, b, c;
      tri->Triangle(t).Get(a, b, c);
      if (reversed) std::swap(b, c);
      const int32_t corners[3] = {local[a], local[b], local[c]};
      out->soup.AddPolygon(corners, corners + 3);
      out->source.triangle_face.push_back(f - 1);
    }
  }

  TopTools_IndexedMapOfShape faces_, edges_, vertices_;
  std::vector<std::vector<int32_t>> edge_points_;  // per edge index: its nodes' points
  std::vector<int32_t> vertex_points_;             // per vertex index: its point or -1
  std::vector<Vec3>* points_ = nullptr;
};

absl::StatusOr<CadTessellation> ReadStepLocked(absl::string_view bytes, const std::string& source,
                                               const StepOptions& options, const StopToken& stop) {
  STEPControl_Reader reader;
  {
    std::istringstream stream{std::string(bytes)};
    if (reader.ReadStream(source.c_str(), stream) != IFSelect_RetDone) {
      return Error(source, "not a STEP file OpenCASCADE can read (ISO 10303-21 parse failed)");
    }
  }
  CadTessellation result;
  PartSource& out = result.source;
  out.format = "step";
  TColStd_SequenceOfAsciiString lengths, angles, solid_angles;
  reader.FileUnits(lengths, angles, solid_angles);
  if (lengths.Length() > 0) out.unit = UnitFromOcctName(lengths(1).ToCString());
  // Transfer in the file's own unit so the mesh keeps the file's numbers; an unknown unit is
  // converted to millimetres by OCCT (the default system unit) and reported as such.
  if (out.unit.millimetres > 0) {
    reader.SetSystemLengthUnit(out.unit.millimetres);
  } else {
    if (!out.unit.name.empty()) {
      out.note = absl::StrCat("unknown length unit '", out.unit.name, "': the mesh is in millimetres");
    }
    out.unit = {"mm", 1.0};
  }
  Handle(StopIndicator) indicator = new StopIndicator(stop);
  reader.TransferRoots(indicator->Start());
  SP_RETURN_IF_ERROR(stop.Check());
  if (reader.NbShapes() == 0) return Error(source, "the STEP file holds no shape OpenCASCADE can transfer");
  const TopoDS_Shape shape = reader.OneShape();

  TopTools_IndexedMapOfShape solids;
  TopExp::MapShapes(shape, TopAbs_SOLID, solids);
  Handle(XSControl_TransferReader) transfer = reader.WS()->TransferReader();
  for (int s = 1; s <= solids.Extent(); ++s) {
    CadSolid info;
    info.index = s;
    info.name = EntityName(transfer, solids(s));
    TopTools_IndexedMapOfShape solid_faces;
    TopExp::MapShapes(solids(s), TopAbs_FACE, solid_faces);
    info.faces = solid_faces.Extent();
    info.bounds = ShapeBounds(solids(s));
    out.solids.push_back(info);
  }

  TopoDS_Shape planned;
  const int solid_count = solids.Extent();
  if (options.solid > 0) {
    if (options.solid > solid_count) {
      return PrefixMessage(FieldMessage()
                               .Field("step.solid")
                               .Text(absl::StrCat(" ", options.solid, ": the file has ", solid_count,
                                                  solid_count == 1 ? " solid" : " solids"))
                               .Status(),
                           absl::StrCat(source, ": "));
    }
    planned = solids(options.solid);
    out.topology = CadTopology::kSolid;
    out.planned_solids = {options.solid};
  } else if (solid_count == 1) {
    planned = solids(1);
    out.topology = CadTopology::kSolid;
    out.planned_solids = {1};
  } else if (solid_count > 1) {
    if (!options.all_solids) {
      std::string list;
      for (const CadSolid& s : out.solids) {
        absl::StrAppend(&list, "\n  solid ", s.index, s.name.empty() ? "" : absl::StrCat(" '", s.name, "'"), ": ",
                        s.faces, " faces, bounding box ", BoxText(s.bounds));
      }
      return PrefixMessage(FieldMessage()
                               .Text(absl::StrCat("the file has ", solid_count, " solids; pick one with "))
                               .Field("step.solid")
                               .Text(" I or plan them together with ")
                               .Field("step.all_solids")
                               .Text(absl::StrCat(":", list))
                               .Status(),
                           absl::StrCat(source, ": "));
    }
    BRep_Builder builder;
    TopoDS_Compound compound;
    builder.MakeCompound(compound);
    for (int s = 1; s <= solid_count; ++s) {
      builder.Add(compound, solids(s));
      out.planned_solids.push_back(s);
    }
    planned = compound;
    out.topology = CadTopology::kSolids;
  } else {
    planned = shape;
    out.topology = CadTopology::kFacesOnly;
  }

  SoupBuilder builder(planned);
  if (builder.face_count() == 0) {
    return Error(source, "the STEP file holds no B-rep face (no solid, shell or surface to plan)");
  }
  if (out.topology == CadTopology::kFacesOnly) {
    absl::StrAppend(&out.note, out.note.empty() ? "" : "; ", "no solid in the file: planning its ",
                    builder.face_count(), " B-rep faces as a shell / surface model");
  }
  const double diagonal = ShapeBounds(planned).Diagonal();
  if (!(diagonal > 0) || !std::isfinite(diagonal)) {
    return Error(source, "the B-rep faces have no extent (empty or non-finite bounding box)");
  }
  out.deflection = options.deflection > 0 ? options.deflection : kDefaultRelativeDeflection * diagonal;
  if (out.deflection < kMinRelativeDeflection * diagonal) {
    return PrefixMessage(
        FieldMessage()
            .Field("step.deflection")
            .Text(absl::StrFormat(" %g is below the limit %g x the part's diagonal (%g)", out.deflection,
                                  kMinRelativeDeflection, kMinRelativeDeflection * diagonal))
            .Status(),
        absl::StrCat(source, ": "));
  }
  out.angular_deflection_rad = options.angular_deflection_deg * kDegToRad;

  IMeshTools_Parameters params;
  params.Deflection = out.deflection;
  params.Angle = out.angular_deflection_rad;
  params.Relative = Standard_False;
  params.InParallel = Standard_False;  // deterministic node order; the plan itself is parallel
  BRepMesh_IncrementalMesh mesher(planned, params, indicator->Start());
  SP_RETURN_IF_ERROR(stop.Check());
  builder.Build(&result);
  if (!out.faces_without_triangles.empty()) {
    std::string names;
    for (size_t k = 0; k < out.faces_without_triangles.size() && k < 20; ++k) {
      absl::StrAppend(&names, k == 0 ? "" : ", ", CadFaceName(out.faces_without_triangles[k]));
    }
    if (out.faces_without_triangles.size() > 20) absl::StrAppend(&names, ", ...");
    absl::StrAppend(&out.note, out.note.empty() ? "" : "; ", out.faces_without_triangles.size(),
                    " B-rep faces got no triangles from OpenCASCADE and are not planned (", names, ")");
  }
  if (result.soup.polygon_count() == 0) {
    return Error(source,
                 absl::StrCat("OpenCASCADE produced no triangle for the ", builder.face_count(), " B-rep faces"));
  }
  return result;
}

}  // namespace

absl::StatusOr<CadTessellation> ReadStep(absl::string_view bytes, const std::string& source_name,
                                         const StepOptions& options, const StopToken& stop) {
  SP_RETURN_IF_ERROR(ValidateStepOptions(options));
  if (bytes.empty()) return Error(source_name, "the file is empty");
  std::lock_guard<std::mutex> lock(StepMutex());
  SilenceOcctMessages();
  // Every OpenCASCADE failure stops here: the caller sees a status naming the file.
  try {
    return ReadStepLocked(bytes, source_name, options, stop);
  } catch (const Standard_Failure& e) {
    return Error(source_name, absl::StrCat("OpenCASCADE failed reading the STEP file: ", e.DynamicType()->Name(), ": ",
                                           e.GetMessageString()));
  } catch (const std::bad_alloc&) {
    return absl::ResourceExhaustedError(absl::StrCat(source_name, ": out of memory reading the STEP file"));
  } catch (const std::exception& e) {
    return Error(source_name, absl::StrCat("OpenCASCADE failed reading the STEP file: ", e.what()));
  } catch (...) {
    return Error(source_name, "OpenCASCADE failed reading the STEP file (unknown exception)");
  }
}

}  // namespace sp
