// `setup-planner visibility MESH --tool-radius R --face I [--directions D] [--refine N]
//   [--tool-length L] [--holder-radius H] [--weld-tolerance T] [--json]`
// The visibility map of one face's centroid over D sphere directions and its conservative cone.
#include <cstdio>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "client/args.h"
#include "client/command.h"
#include "client/part_options.h"
#include "client/tool_options.h"
#include "core/cad/load_part.h"
#include "core/common/status_macros.h"
#include "core/visibility/visibility_cone.h"
#include "core/visibility/visibility_map.h"
#include "nlohmann/json.hpp"

namespace sp::cli {
namespace {

nlohmann::json Json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

absl::Status Run(const Args& args, std::ostream& out) {
  if (args.positional().size() != 1) {
    return absl::InvalidArgumentError("expected exactly one MESH file");
  }
  SP_ASSIGN_OR_RETURN(const ToolSpec tool, ParseToolOptions(args));
  if (!args.Has("face")) return absl::InvalidArgumentError("--face I is required");
  SP_ASSIGN_OR_RETURN(const int64_t face, args.GetInt("face", 0));
  VisibilityMapOptions options;
  SP_ASSIGN_OR_RETURN(const int64_t count, args.GetInt("directions", options.directions));
  SP_ASSIGN_OR_RETURN(const int64_t refine, args.GetInt("refine", options.refine_levels));
  if (count < 1 || count > (1 << 20)) {
    return absl::InvalidArgumentError(absl::StrCat("--directions ", count, " is outside 1..1048576"));
  }
  if (refine < 0 || refine > 16) {
    return absl::InvalidArgumentError(absl::StrCat("--refine ", refine, " is outside 0..16"));
  }
  options.directions = static_cast<int>(count);
  options.refine_levels = static_cast<int>(refine);
  SP_ASSIGN_OR_RETURN(const PartLoadOptions load, ParsePartLoadOptions(args));
  SP_ASSIGN_OR_RETURN(const LoadedPart part, LoadPartFile(args.positional()[0], load));
  const TriangleMesh& mesh = part.loaded.mesh;
  const int64_t faces = static_cast<int64_t>(mesh.faces.size());
  if (face < 0 || face >= faces) {
    return absl::InvalidArgumentError(
        absl::StrCat("--face ", face, " is outside 0..", faces - 1, " of ", args.positional()[0]));
  }
  const Vec3 normal = FaceNormal(mesh, static_cast<int32_t>(face));
  if (SquaredNorm(normal) == 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("face ", face, " of ", args.positional()[0], " is degenerate (zero area)"));
  }
  const Vec3 point = FaceCentroid(mesh, static_cast<int32_t>(face));
  SP_ASSIGN_OR_RETURN(const auto oracle, AccessibilityOracle::Build(mesh, tool));
  const DirectionSet directions(options.directions, options.refine_neighbours);
  const VisibilityMap map = ComputeVisibilityMap(*oracle, point, normal, directions, options);
  const VisibilityCone cone = FitVisibilityCone(map, directions, normal);

  int64_t base_accessible = 0, inside = 0;
  for (int i = 0; i < directions.size(); ++i) {
    base_accessible += map.Accessible(i);
    inside += map.Accessible(i) && cone.region.Contains(directions.directions()[i]);
  }
  if (args.Has("json")) {
    nlohmann::json j;
    j["face"] = face;
    j["point"] = Json(point);
    j["normal"] = Json(normal);
    j["tool"] = {{"radius", tool.radius}, {"length", tool.length}, {"holder_radius", tool.holder_radius}};
    j["tolerance"] = oracle->tolerance();
    j["start_clear"] = map.start_clear;
    j["accessible_from_nowhere"] = cone.accessible_from_nowhere;
    j["directions"] = nlohmann::json::array();
    j["accessible"] = nlohmann::json::array();
    for (int i = 0; i < directions.size(); ++i) {
      j["directions"].push_back(Json(directions.directions()[i]));
      j["accessible"].push_back(map.Accessible(i) ? 1 : 0);
    }
    j["refined_directions"] = nlohmann::json::array();
    j["refined_accessible"] = nlohmann::json::array();
    for (size_t i = 0; i < map.refined_directions.size(); ++i) {
      j["refined_directions"].push_back(Json(map.refined_directions[i]));
      j["refined_accessible"].push_back(static_cast<int>(map.refined_accessible[i]));
    }
    nlohmann::json c;
    c["empty"] = cone.region.IsEmpty();
    c["axis"] = Json(cone.axis);
    c["halfspaces"] = nlohmann::json::array();
    for (const Vec3& h : cone.region.halfspaces()) c["halfspaces"].push_back(Json(h));
    c["vertices"] = nlohmann::json::array();
    for (const Vec3& v : cone.region.Vertices()) c["vertices"].push_back(Json(v));
    c["accessible_directions_inside"] = inside;
    j["cone"] = std::move(c);
    out << j.dump() << "\n";
    return absl::OkStatus();
  }
  out << args.positional()[0] << " face " << face << " centroid (" << point.x << ", " << point.y << ", " << point.z
      << ") normal (" << normal.x << ", " << normal.y << ", " << normal.z << ")\n";
  out << "  tool radius " << tool.radius << ", tolerance " << oracle->tolerance() << "\n";
  if (!map.start_clear) {
    out << "  the ball at the face overlaps the part (a corner tighter than the tool): "
           "accessible from nowhere\n";
    return absl::OkStatus();
  }
  out << "  visibility map: " << base_accessible << " of " << directions.size() << " directions accessible";
  if (!map.refined_directions.empty()) {
    out << " (+" << map.AccessibleCount() - base_accessible << " of " << map.refined_directions.size() << " refined)";
  }
  out << "\n";
  if (cone.accessible_from_nowhere) {
    out << "  accessible from nowhere\n";
    return absl::OkStatus();
  }
  out << "  cone: axis (" << cone.axis.x << ", " << cone.axis.y << ", " << cone.axis.z << "), "
      << cone.region.halfspaces().size() << " half-spaces, holds " << inside << " of " << base_accessible
      << " accessible directions\n";
  return absl::OkStatus();
}

}  // namespace

int RunVisibility(const CommandArgs& argv) {
  OptionSpec spec{{"face", "directions", "refine"}, {"json"}};
  spec.with_value.insert(ToolOptionsWithValue().begin(), ToolOptionsWithValue().end());
  spec.with_value.insert(PartOptionsWithValue().begin(), PartOptionsWithValue().end());
  spec.switches.insert(PartOptionSwitches().begin(), PartOptionSwitches().end());
  auto args = Args::Parse(argv, spec);
  if (!args.ok()) return ReportError("visibility", args.status());
  const absl::Status status = Run(*args, std::cout);
  return status.ok() ? 0 : ReportError("visibility", status);
}

}  // namespace sp::cli
