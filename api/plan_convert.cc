#include "api/plan_convert.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/common/angles.h"
#include "core/common/status_macros.h"

namespace sp::api {
namespace {

void Vec3ToProto(const Vec3& v, v1::Vec3* out) {
  out->set_x(v.x);
  out->set_y(v.y);
  out->set_z(v.z);
}

Vec3 Vec3FromProto(const v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }

template <typename T, typename Repeated>
std::vector<T> ToVector(const Repeated& values) {
  return std::vector<T>(values.begin(), values.end());
}

template <size_t N, typename Repeated>
absl::Status ToArray(const Repeated& values, const std::string& field, std::array<double, N>* out) {
  if (values.size() != static_cast<int>(N)) {
    return absl::InvalidArgumentError(absl::StrCat(field, " has ", values.size(), " values, expected ", N));
  }
  for (size_t i = 0; i < N; ++i) (*out)[i] = values[static_cast<int>(i)];
  return absl::OkStatus();
}

}  // namespace

v1::MeshFormat MeshFormatToProto(MeshFormat format) {
  switch (format) {
    case MeshFormat::kStl:
      return v1::MESH_FORMAT_STL;
    case MeshFormat::kObj:
      return v1::MESH_FORMAT_OBJ;
    case MeshFormat::kPly:
      return v1::MESH_FORMAT_PLY;
    case MeshFormat::kOff:
      return v1::MESH_FORMAT_OFF;
    case MeshFormat::kStep:
      return v1::MESH_FORMAT_STEP;
    case MeshFormat::k3mf:
      return v1::MESH_FORMAT_3MF;
  }
  return v1::MESH_FORMAT_UNSPECIFIED;
}

absl::StatusOr<MeshFormat> MeshFormatFromProto(int format, const char* field) {
  switch (format) {
    case v1::MESH_FORMAT_STL:
      return MeshFormat::kStl;
    case v1::MESH_FORMAT_OBJ:
      return MeshFormat::kObj;
    case v1::MESH_FORMAT_PLY:
      return MeshFormat::kPly;
    case v1::MESH_FORMAT_OFF:
      return MeshFormat::kOff;
    case v1::MESH_FORMAT_STEP:
      return MeshFormat::kStep;
    case v1::MESH_FORMAT_3MF:
      return MeshFormat::k3mf;
    case v1::MESH_FORMAT_UNSPECIFIED:
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": the file format is not set (STL, OBJ, PLY, OFF, STEP or 3MF)"));
    default:
      return absl::InvalidArgumentError(absl::StrCat(field, ": unknown file format ", format));
  }
}

void LoadOptionsToProto(const LoadOptions& options, v1::LoadOptions* out) {
  out->set_weld_relative_tolerance(options.weld.relative_tolerance);
  out->set_skip_orientation_repair(!options.orient.repair);
}

absl::StatusOr<LoadOptions> LoadOptionsFromProto(const v1::LoadOptions& options) {
  const double tolerance = options.weld_relative_tolerance();
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("load.weld_relative_tolerance: ", tolerance, " is not a finite value >= 0"));
  }
  LoadOptions out;
  out.weld.relative_tolerance = tolerance;
  out.orient.repair = !options.skip_orientation_repair();
  return out;
}

void StepOptionsToProto(const StepOptions& options, v1::LoadOptions* out) {
  out->set_step_deflection(options.deflection);
  out->set_step_angular_deflection_deg(options.angular_deflection_deg);
  out->set_step_solid(options.solid);
  out->set_step_all_solids(options.all_solids);
}

absl::StatusOr<StepOptions> StepOptionsFromProto(const v1::LoadOptions& options) {
  StepOptions out;
  out.deflection = options.step_deflection();
  if (options.step_angular_deflection_deg() != 0) out.angular_deflection_deg = options.step_angular_deflection_deg();
  out.solid = options.step_solid();
  out.all_solids = options.step_all_solids();
  SP_RETURN_IF_ERROR(ValidateStepOptions(out));
  return out;
}

int64_t RequestFaceCount(const v1::Mesh& mesh) {
  if (mesh.has_arrays()) return mesh.arrays().indices_size() / 3;
  return -1;
}

absl::StatusOr<LoadedPart> LoadRequestPart(const v1::Mesh& mesh, const PartLoadOptions& load, int64_t max_faces,
                                           const StopToken& stop, absl::StatusCode over_limit) {
  PartLoadOptions options = load;
  auto too_many = [max_faces, over_limit](int64_t faces) {
    return absl::Status(over_limit, absl::StrCat("mesh: ", faces, " faces exceed this server's limit of ", max_faces,
                                                 " (--max-faces)"));
  };
  switch (mesh.source_case()) {
    case v1::Mesh::kArrays: {
      const v1::MeshArrays& arrays = mesh.arrays();
      const int64_t faces = arrays.indices_size() / 3;
      if (max_faces > 0 && faces > max_faces) return too_many(faces);
      if (arrays.indices_size() == 0) {
        return absl::InvalidArgumentError("mesh.arrays.indices: the mesh has no triangle");
      }
      // The core loader takes std::vector; the copy is small next to the welding it does.
      LoadedPart part;
      SP_ASSIGN_OR_RETURN(part.loaded,
                          LoadMeshArrays(ToVector<double>(arrays.coordinates()), ToVector<int64_t>(arrays.indices()),
                                         "mesh.arrays", options.mesh, stop));
      part.source.format = "arrays";
      return part;
    }
    case v1::Mesh::kFile: {
      const v1::MeshFile& file = mesh.file();
      SP_ASSIGN_OR_RETURN(MeshFormat format, MeshFormatFromProto(file.format(), "mesh.file.format"));
      if (file.data().empty()) {
        return absl::InvalidArgumentError("mesh.file.data: the file is empty");
      }
      // A triangle costs at most three points (STL) and one polygon, so this bounds the reader
      // before it allocates for a hostile header.
      if (max_faces > 0) options.mesh.limits.max_elements = 3 * max_faces;
      const std::string name = file.name().empty() ? std::string("mesh.file") : absl::StrCat("mesh.file ", file.name());
      SP_ASSIGN_OR_RETURN(LoadedPart loaded, LoadPartBytes(file.data(), format, name, options, stop));
      const int64_t faces = static_cast<int64_t>(loaded.loaded.mesh.faces.size());
      if (max_faces > 0 && faces > max_faces) return too_many(faces);
      return loaded;
    }
    case v1::Mesh::SOURCE_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("mesh: neither arrays nor file is set");
}

absl::StatusOr<LoadedMesh> LoadRequestMesh(const v1::Mesh& mesh, const LoadOptions& load, int64_t max_faces,
                                           absl::StatusCode over_limit) {
  PartLoadOptions options;
  options.mesh = load;
  SP_ASSIGN_OR_RETURN(LoadedPart part, LoadRequestPart(mesh, options, max_faces, {}, over_limit));
  return std::move(part.loaded);
}

void PlanOptionsToProto(const PlanOptions& options, v1::Tool* tool, v1::PlanOptions* out) {
  tool->set_radius(options.tool.radius);
  tool->set_length(options.tool.length);
  tool->set_holder_radius(options.tool.holder_radius);
  out->set_setups(options.setups);
  out->set_clusters(options.clusters);
  out->set_cluster_method(options.cluster_method == ClusterMethod::kGeodesicGrid ? v1::CLUSTER_METHOD_GEODESIC_GRID
                                                                                 : v1::CLUSTER_METHOD_K_MEANS);
  out->set_directions(options.directions);
  out->set_samples(options.samples);
  out->set_seed(options.seed);
  out->set_stepover(options.stepover);
  out->set_refine(options.refine);
  out->set_algorithm(options.algorithm == MhpAlgorithm::kBruteForce ? v1::MHP_ALGORITHM_BRUTE_FORCE
                                                                    : v1::MHP_ALGORITHM_SWEEP);
  out->set_auto_setups(options.auto_setups);
  out->set_alternatives(options.alternatives);
}

absl::StatusOr<PlanOptions> PlanOptionsFromProto(const v1::Tool& tool, const v1::PlanOptions& options) {
  PlanOptions out;
  out.tool.radius = tool.radius();
  out.tool.length = tool.length();
  out.tool.holder_radius = tool.holder_radius();
  if (options.setups() != 0) out.setups = options.setups();
  out.auto_setups = options.auto_setups();
  out.alternatives = options.alternatives();
  out.clusters = options.clusters();
  switch (options.cluster_method()) {
    case v1::CLUSTER_METHOD_UNSPECIFIED:
    case v1::CLUSTER_METHOD_K_MEANS:
      out.cluster_method = ClusterMethod::kKMeans;
      break;
    case v1::CLUSTER_METHOD_GEODESIC_GRID:
      out.cluster_method = ClusterMethod::kGeodesicGrid;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("options.cluster_method: unknown value ", options.cluster_method()));
  }
  out.directions = options.directions();
  out.samples = options.samples();
  if (options.has_seed()) out.seed = options.seed();
  out.stepover = options.stepover();
  if (options.has_refine()) out.refine = options.refine();
  switch (options.algorithm()) {
    case v1::MHP_ALGORITHM_UNSPECIFIED:
    case v1::MHP_ALGORITHM_SWEEP:
      out.algorithm = MhpAlgorithm::kSweep;
      break;
    case v1::MHP_ALGORITHM_BRUTE_FORCE:
      out.algorithm = MhpAlgorithm::kBruteForce;
      break;
    default:
      return absl::InvalidArgumentError(absl::StrCat("options.algorithm: unknown value ", options.algorithm()));
  }
  return out;
}

void SetupPlanToProto(const SetupPlan& plan, v1::SetupPlan* out) {
  for (const Setup& s : plan.setups) {
    v1::Setup* p = out->add_setups();
    Vec3ToProto(s.direction, p->mutable_direction());
    for (double v : s.rotation) p->add_rotation(v);
    for (double v : s.quaternion) p->add_quaternion(v);
    p->set_face_count(s.face_count);
    p->set_area(s.area);
    p->set_mean_angle(s.mean_angle);
    p->set_max_angle(s.max_angle);
    p->set_max_scallop_height(s.max_scallop_height);
    for (const Patch& patch : s.patches) {
      v1::Patch* q = p->add_patches();
      q->set_face_count(patch.face_count);
      q->set_area(patch.area);
      q->mutable_faces()->Add(patch.faces.begin(), patch.faces.end());
    }
    p->set_nearest_axis(s.nearest_axis);
    p->set_axis_angle(s.axis_angle);
    p->set_frame_direction(s.frame_direction);
    p->set_exclusive_face_count(s.exclusive_face_count);
    p->set_exclusive_area(s.exclusive_area);
    p->mutable_exclusive_faces()->Add(s.exclusive_faces.begin(), s.exclusive_faces.end());
  }
  out->mutable_face_setup()->Add(plan.face_setup.begin(), plan.face_setup.end());
  out->mutable_face_scallop_height()->Add(plan.face_scallop_height.begin(), plan.face_scallop_height.end());
  out->set_objective(plan.objective);
  out->set_served_quality(plan.served_quality);
  out->set_total_area(plan.total_area);
  out->set_assigned_area(plan.assigned_area);
  out->set_coverage(plan.coverage);
  out->set_unreachable_area(plan.unreachable_area);
  out->mutable_unreachable_faces()->Add(plan.unreachable_faces.begin(), plan.unreachable_faces.end());
  for (const Vec3& d : plan.unrefined_directions) Vec3ToProto(d, out->add_unrefined_directions());
  Vec3ToProto(plan.part_frame.x, out->mutable_part_frame()->mutable_x());
  Vec3ToProto(plan.part_frame.y, out->mutable_part_frame()->mutable_y());
  Vec3ToProto(plan.part_frame.z, out->mutable_part_frame()->mutable_z());
  out->mutable_part_frame()->set_from_planar_faces(plan.part_frame.from_planar_faces);
  out->set_unrefined_served_quality(plan.unrefined_served_quality);
  out->set_unrefined_coverage(plan.unrefined_coverage);
  out->set_mhp_feasible(plan.mhp_feasible);
  out->set_mhp_note(plan.mhp_note);
  for (const GaussCluster& c : plan.clusters) {
    v1::GaussCluster* q = out->add_clusters();
    Vec3ToProto(c.normal, q->mutable_normal());
    q->set_weight(c.weight);
    q->set_setup(c.setup);
  }
  out->set_reachable_area(plan.reachable_area);
  out->set_selection_note(plan.selection_note);
  for (const PlanAlternative& a : plan.alternatives) {
    v1::PlanAlternative* q = out->add_alternatives();
    for (const Vec3& d : a.directions) Vec3ToProto(d, q->add_directions());
    for (const std::string& name : a.nearest_axes) q->add_nearest_axes(name);
    q->mutable_axis_angles()->Add(a.axis_angles.begin(), a.axis_angles.end());
    q->set_frame_directions(a.frame_directions);
    q->set_assigned_area(a.assigned_area);
    q->set_coverage(a.coverage);
    q->set_served_quality(a.served_quality);
  }
  v1::PlanStats* stats = out->mutable_stats();
  stats->set_faces(plan.stats.faces);
  stats->set_valid_faces(plan.stats.valid_faces);
  stats->set_samples(plan.stats.samples);
  stats->set_clusters(plan.stats.clusters);
  stats->set_directions(plan.stats.directions);
  stats->set_rays(plan.stats.rays);
  for (const StageTiming& t : plan.stats.timings) {
    v1::StageTiming* q = stats->add_timings();
    q->set_stage(t.stage);
    q->set_seconds(t.seconds);
  }
}

absl::StatusOr<SetupPlan> SetupPlanFromProto(const v1::SetupPlan& plan) {
  SetupPlan out;
  out.setups.reserve(plan.setups_size());
  for (int i = 0; i < plan.setups_size(); ++i) {
    const v1::Setup& p = plan.setups(i);
    const std::string field = absl::StrCat("plan.setups[", i, "]");
    Setup s;
    s.direction = Vec3FromProto(p.direction());
    SP_RETURN_IF_ERROR(ToArray(p.rotation(), field + ".rotation", &s.rotation));
    SP_RETURN_IF_ERROR(ToArray(p.quaternion(), field + ".quaternion", &s.quaternion));
    s.face_count = p.face_count();
    s.area = p.area();
    s.mean_angle = p.mean_angle();
    s.max_angle = p.max_angle();
    s.max_scallop_height = p.max_scallop_height();
    for (const v1::Patch& q : p.patches()) {
      Patch patch;
      patch.face_count = q.face_count();
      patch.area = q.area();
      patch.faces = ToVector<int32_t>(q.faces());
      s.patches.push_back(std::move(patch));
    }
    s.nearest_axis = p.nearest_axis();
    s.axis_angle = p.axis_angle();
    s.frame_direction = p.frame_direction();
    s.exclusive_face_count = p.exclusive_face_count();
    s.exclusive_area = p.exclusive_area();
    s.exclusive_faces = ToVector<int32_t>(p.exclusive_faces());
    out.setups.push_back(std::move(s));
  }
  if (plan.has_part_frame()) {
    out.part_frame.x = Vec3FromProto(plan.part_frame().x());
    out.part_frame.y = Vec3FromProto(plan.part_frame().y());
    out.part_frame.z = Vec3FromProto(plan.part_frame().z());
    out.part_frame.from_planar_faces = plan.part_frame().from_planar_faces();
  }
  out.face_setup = ToVector<int32_t>(plan.face_setup());
  out.face_scallop_height = ToVector<double>(plan.face_scallop_height());
  out.objective = plan.objective();
  out.served_quality = plan.served_quality();
  out.total_area = plan.total_area();
  out.assigned_area = plan.assigned_area();
  out.coverage = plan.coverage();
  out.unreachable_area = plan.unreachable_area();
  out.unreachable_faces = ToVector<int32_t>(plan.unreachable_faces());
  for (const v1::Vec3& d : plan.unrefined_directions()) {
    out.unrefined_directions.push_back(Vec3FromProto(d));
  }
  out.unrefined_served_quality = plan.unrefined_served_quality();
  out.unrefined_coverage = plan.unrefined_coverage();
  out.mhp_feasible = plan.mhp_feasible();
  out.mhp_note = plan.mhp_note();
  for (const v1::GaussCluster& c : plan.clusters()) {
    out.clusters.push_back({Vec3FromProto(c.normal()), c.weight(), c.setup()});
  }
  out.reachable_area = plan.reachable_area();
  out.selection_note = plan.selection_note();
  for (int i = 0; i < plan.alternatives_size(); ++i) {
    const v1::PlanAlternative& q = plan.alternatives(i);
    if (q.nearest_axes_size() != q.directions_size() || q.axis_angles_size() != q.directions_size()) {
      return absl::InvalidArgumentError(absl::StrCat("plan.alternatives[", i, "]: ", q.directions_size(),
                                                     " directions but ", q.nearest_axes_size(), " nearest_axes and ",
                                                     q.axis_angles_size(), " axis_angles"));
    }
    PlanAlternative a;
    for (const v1::Vec3& d : q.directions()) a.directions.push_back(Vec3FromProto(d));
    a.nearest_axes.assign(q.nearest_axes().begin(), q.nearest_axes().end());
    a.axis_angles = ToVector<double>(q.axis_angles());
    a.frame_directions = q.frame_directions();
    a.assigned_area = q.assigned_area();
    a.coverage = q.coverage();
    a.served_quality = q.served_quality();
    out.alternatives.push_back(std::move(a));
  }
  const v1::PlanStats& stats = plan.stats();
  out.stats.faces = stats.faces();
  out.stats.valid_faces = stats.valid_faces();
  out.stats.samples = stats.samples();
  out.stats.clusters = stats.clusters();
  out.stats.directions = stats.directions();
  out.stats.rays = stats.rays();
  for (const v1::StageTiming& t : stats.timings()) {
    out.stats.timings.push_back({t.stage(), t.seconds()});
  }
  return out;
}

void MeshSummaryToProto(const LoadedMesh& mesh, v1::MeshSummary* out) {
  const MeshReport& r = mesh.report;
  out->set_vertices(r.vertex_count);
  out->set_faces(r.face_count);
  out->set_input_points(mesh.input_points);
  out->set_input_polygons(mesh.polygons);
  out->set_surface_area(r.surface_area);
  out->set_closed(r.closed);
  out->set_degenerate_faces(static_cast<int64_t>(r.degenerate_faces.size()));
  out->set_duplicate_faces(static_cast<int64_t>(r.duplicate_faces.size()));
  out->set_faces_reoriented(r.faces_reoriented);
  out->set_flipped_outward(r.flipped_outward);
}

void PartSourceToProto(const PartSource& source, v1::MeshSummary* out) {
  out->set_format(source.format);
  out->set_unit(source.unit.name);
  out->set_unit_mm(source.unit.millimetres);
  out->set_topology(CadTopologyName(source.topology));
  out->set_cad_faces(source.face_count);
  for (const CadSolid& s : source.solids) {
    v1::CadSolid* p = out->add_solids();
    p->set_index(s.index);
    p->set_name(s.name);
    p->set_faces(s.faces);
    Vec3ToProto(s.bounds.min, p->mutable_bbox_min());
    Vec3ToProto(s.bounds.max, p->mutable_bbox_max());
  }
  out->mutable_planned_solids()->Add(source.planned_solids.begin(), source.planned_solids.end());
  out->set_deflection(source.deflection);
  out->set_angular_deflection_deg(source.angular_deflection_rad * kRadToDeg);
  out->set_note(source.note);
  out->mutable_faces_without_triangles()->Add(source.faces_without_triangles.begin(),
                                              source.faces_without_triangles.end());
}

absl::StatusOr<PartSource> PartSourceFromProto(const v1::MeshSummary& summary, const v1::SetupPlan& plan) {
  PartSource source;
  source.format = summary.format();
  source.unit.name = summary.unit();
  source.unit.millimetres = summary.unit_mm();
  bool known = false;
  for (CadTopology t : {CadTopology::kMesh, CadTopology::kSolid, CadTopology::kSolids, CadTopology::kFacesOnly}) {
    if (summary.topology() == CadTopologyName(t)) {
      source.topology = t;
      known = true;
    }
  }
  if (!known) return absl::InvalidArgumentError(absl::StrCat("mesh.topology: '", summary.topology(), "' is unknown"));
  source.face_count = summary.cad_faces();
  for (const v1::CadSolid& p : summary.solids()) {
    CadSolid s;
    s.index = p.index();
    s.name = p.name();
    s.faces = p.faces();
    s.bounds.min = Vec3FromProto(p.bbox_min());
    s.bounds.max = Vec3FromProto(p.bbox_max());
    source.solids.push_back(std::move(s));
  }
  source.planned_solids = ToVector<int32_t>(summary.planned_solids());
  source.deflection = summary.deflection();
  source.angular_deflection_rad = summary.angular_deflection_deg() * kDegToRad;
  source.faces_without_triangles = ToVector<int32_t>(summary.faces_without_triangles());
  source.note = summary.note();
  source.triangle_face = ToVector<int32_t>(plan.triangle_cad_face());
  return source;
}

void CadFacesToProto(const std::vector<CadFaceResult>& faces, const std::vector<int32_t>& triangle_face,
                     v1::SetupPlan* out) {
  for (const CadFaceResult& f : faces) {
    v1::CadFace* p = out->add_cad_faces();
    p->set_name(CadFaceName(f.face));
    p->set_setup(f.setup);
    p->set_split(f.split);
    p->set_area(f.area);
    p->set_triangles(f.triangles);
    p->mutable_area_per_setup()->Add(f.area_per_setup.begin(), f.area_per_setup.end());
    p->set_unassigned_area(f.unassigned_area);
  }
  out->mutable_triangle_cad_face()->Add(triangle_face.begin(), triangle_face.end());
}

absl::StatusOr<std::vector<CadFaceResult>> CadFacesFromProto(const v1::SetupPlan& plan) {
  std::vector<CadFaceResult> out;
  for (int i = 0; i < plan.cad_faces_size(); ++i) {
    const v1::CadFace& p = plan.cad_faces(i);
    const std::string field = absl::StrCat("plan.cad_faces[", i, "]");
    int index = 0;
    if (p.name().rfind("Face", 0) != 0 || !absl::SimpleAtoi(p.name().substr(4), &index) || index < 1) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".name: '", p.name(), "' is not Face<k>"));
    }
    if (p.area_per_setup_size() != plan.setups_size()) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".area_per_setup has ", p.area_per_setup_size(),
                                                     " values for ", plan.setups_size(), " setups"));
    }
    CadFaceResult f;
    f.face = index - 1;
    f.setup = p.setup();
    f.split = p.split();
    f.area = p.area();
    f.triangles = p.triangles();
    f.area_per_setup = ToVector<double>(p.area_per_setup());
    f.unassigned_area = p.unassigned_area();
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace sp::api
