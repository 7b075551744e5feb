// `setup-planner mesh-info FILE [--weld-tolerance T] [--json]`
#include <cstdio>
#include <iostream>

#include "absl/strings/str_format.h"
#include "client/args.h"
#include "client/command.h"
#include "client/mesh_json.h"
#include "client/part_options.h"
#include "core/cad/load_part.h"

namespace sp::cli {

nlohmann::json MeshReportJson(const LoadedMesh& loaded) {
  const MeshReport& r = loaded.report;
  auto first = [](const std::vector<int32_t>& v) {
    return std::vector<int32_t>(v.begin(), v.begin() + std::min<size_t>(v.size(), 1000));
  };
  return {
      {"vertices", r.vertex_count},
      {"faces", r.face_count},
      {"input_points", loaded.input_points},
      {"input_polygons", loaded.polygons},
      {"bbox_min", ToJson(r.bbox_min)},
      {"bbox_max", ToJson(r.bbox_max)},
      {"bbox_diagonal", r.bbox_diagonal},
      {"surface_area", r.surface_area},
      {"degenerate_faces", r.degenerate_faces.size()},
      {"degenerate_face_indices", first(r.degenerate_faces)},
      {"duplicate_faces", r.duplicate_faces.size()},
      {"duplicate_face_indices", first(r.duplicate_faces)},
      {"boundary_edges", r.boundary_edges},
      {"non_manifold_edges", r.non_manifold_edges},
      {"inconsistently_oriented_edges", r.inconsistent_edges},
      {"connected_components", r.connected_components},
      {"closed", r.closed},
      {"signed_volume", r.signed_volume},
      {"faces_reoriented", r.faces_reoriented},
      {"flipped_outward", r.flipped_outward},
  };
}

namespace {

void PrintReport(const std::string& path, const LoadedMesh& loaded) {
  const MeshReport& r = loaded.report;
  std::printf("%s\n", path.c_str());
  std::printf("  vertices %lld, faces %lld (from %lld points, %lld polygons)\n", static_cast<long long>(r.vertex_count),
              static_cast<long long>(r.face_count), static_cast<long long>(loaded.input_points),
              static_cast<long long>(loaded.polygons));
  std::printf("  bounding box  [%g, %g, %g] .. [%g, %g, %g]  (diagonal %g)\n", r.bbox_min.x, r.bbox_min.y, r.bbox_min.z,
              r.bbox_max.x, r.bbox_max.y, r.bbox_max.z, r.bbox_diagonal);
  std::printf("  surface area  %.6g\n", r.surface_area);
  std::printf("  signed volume %.6g\n", r.signed_volume);
  std::printf("  closed        %s\n", r.closed ? "yes" : "no");
  std::printf("  components    %lld\n", static_cast<long long>(r.connected_components));
  std::printf("  boundary edges %lld, non-manifold edges %lld, inconsistently oriented edges %lld\n",
              static_cast<long long>(r.boundary_edges), static_cast<long long>(r.non_manifold_edges),
              static_cast<long long>(r.inconsistent_edges));
  std::printf("  degenerate faces %zu, duplicate faces %zu\n", r.degenerate_faces.size(), r.duplicate_faces.size());
  if (r.faces_reoriented > 0) {
    std::printf("  repaired: %lld faces reversed to agree with their neighbours\n",
                static_cast<long long>(r.faces_reoriented));
  }
  if (r.flipped_outward) std::printf("  repaired: the mesh was wound inward and was flipped outward\n");
  if (!r.closed && r.boundary_edges > 0) {
    std::printf("  note: the mesh is open; if it should be closed, try --weld-tolerance 1e-6\n");
  }
}

}  // namespace

int RunMeshInfo(const CommandArgs& argv) {
  OptionSpec spec{{}, {"json"}};
  spec.with_value.insert(PartOptionsWithValue().begin(), PartOptionsWithValue().end());
  spec.switches.insert(PartOptionSwitches().begin(), PartOptionSwitches().end());
  auto args = Args::Parse(argv, spec);
  if (!args.ok()) return ReportError("mesh-info", args.status());
  if (args->positional().size() != 1) {
    return ReportError("mesh-info", absl::InvalidArgumentError("expected exactly one mesh FILE"));
  }
  auto options = ParsePartLoadOptions(*args);
  if (!options.ok()) return ReportError("mesh-info", options.status());
  const std::string path = args->positional()[0];
  auto part = LoadPartFile(path, *options);
  if (!part.ok()) return ReportError("mesh-info", part.status());
  if (args->Has("json")) {
    nlohmann::json j = MeshReportJson(part->loaded);
    j["file"] = path;
    j["source"] = PartSourceJson(part->source);
    std::cout << j.dump(2) << "\n";
  } else {
    PrintReport(path, part->loaded);
    std::cout << PartSourceSummary(part->source);
  }
  return 0;
}

}  // namespace sp::cli
