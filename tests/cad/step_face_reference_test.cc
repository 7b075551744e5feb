// The B-rep face behind every triangle, checked against OpenCASCADE itself as the reference: the
// area of the triangles labelled k approximates the exact area (BRepGProp) of face k + 1 of
// TopExp::MapShapes(solid, TopAbs_FACE) -- FreeCAD's FaceN -- and each triangle's normal points
// the way the face's outward normal does at that point, reversed faces included.
#include <BRepAdaptor_Surface.hxx>
#include <BRepGProp.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_Surface.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <string>
#include <vector>

#include "core/cad/load_part.h"
#include "gtest/gtest.h"
#include "tests/cad/cad_test_files.h"

namespace sp {
namespace {

struct ReferenceFace {
  double area = 0;
  Handle(Geom_Surface) surface;
  bool reversed = false;
};

std::vector<ReferenceFace> ReferenceFaces(const std::string& path) {
  STEPControl_Reader reader;
  EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
  reader.TransferRoots();
  TopTools_IndexedMapOfShape solids, faces;
  TopExp::MapShapes(reader.OneShape(), TopAbs_SOLID, solids);
  EXPECT_EQ(solids.Extent(), 1);
  TopExp::MapShapes(solids(1), TopAbs_FACE, faces);
  std::vector<ReferenceFace> out;
  for (int i = 1; i <= faces.Extent(); ++i) {
    const TopoDS_Face& face = TopoDS::Face(faces(i));
    GProp_GProps props;
    BRepGProp::SurfaceProperties(face, props);
    out.push_back({props.Mass(), BRep_Tool::Surface(face), face.Orientation() == TopAbs_REVERSED});
  }
  return out;
}

class StepFaceReference : public ::testing::TestWithParam<const char*> {};

TEST_P(StepFaceReference, TrianglesOfFaceKCoverFaceKAndFaceOutward) {
  const std::string path = testing::StepPath(GetParam());
  const std::vector<ReferenceFace> reference = ReferenceFaces(path);
  PartLoadOptions options = testing::InProcessStep();
  options.mesh.orient.repair = false;
  auto part = LoadPartFile(path, options);
  ASSERT_TRUE(part.ok()) << part.status();
  ASSERT_EQ(part->source.face_count, static_cast<int32_t>(reference.size()));
  const TriangleMesh& mesh = part->loaded.mesh;
  std::vector<double> area(reference.size(), 0.0);
  int reversed_faces = 0;
  for (const ReferenceFace& f : reference) reversed_faces += f.reversed;
  int64_t checked = 0, outward = 0;
  for (size_t t = 0; t < mesh.faces.size(); ++t) {
    const int32_t k = part->source.triangle_face[t];
    area[k] += FaceArea(mesh, static_cast<int32_t>(t));
    const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(t));
    if (Norm(n) == 0) continue;
    const Vec3 c = FaceCentroid(mesh, static_cast<int32_t>(t));
    GeomAPI_ProjectPointOnSurf projection(gp_Pnt(c.x, c.y, c.z), reference[k].surface);
    if (projection.NbPoints() == 0) continue;
    double u, v;
    projection.LowerDistanceParameters(u, v);
    gp_Pnt p;
    gp_Vec du, dv;
    reference[k].surface->D1(u, v, p, du, dv);
    gp_Vec normal = du.Crossed(dv);
    if (normal.Magnitude() < 1e-12) continue;
    if (reference[k].reversed) normal.Reverse();
    ++checked;
    outward += normal.X() * n.x + normal.Y() * n.y + normal.Z() * n.z > 0;
  }
  // Chords inside curved faces cut a little area; planar faces match to round-off.
  for (size_t k = 0; k < reference.size(); ++k) {
    EXPECT_NEAR(area[k], reference[k].area, 0.01 * reference[k].area + 1e-9) << "Face" << k + 1;
  }
  EXPECT_GT(reversed_faces, 0) << "the part should exercise reversed faces";
  EXPECT_GT(checked, static_cast<int64_t>(mesh.faces.size()) / 2);
  EXPECT_EQ(outward, checked);
}

INSTANTIATE_TEST_SUITE_P(Corpus, StepFaceReference, ::testing::Values("l_bracket_caxif.stp", "plate_caxif.stp"));

}  // namespace
}  // namespace sp
