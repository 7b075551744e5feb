// `setup-planner access MESH --tool-radius R --direction x,y,z [--direction ...]
//   [--tool-length L] [--holder-radius H] [--weld-tolerance T] [--json]`
// Per face (its centroid, the exact definition of docs/ACCESSIBILITY.md, not the cone
// approximation): whether the tool reaches it from each direction.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/args.h"
#include "client/command.h"
#include "client/part_options.h"
#include "client/tool_options.h"
#include "core/cad/load_part.h"
#include "core/common/status_macros.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/face_access.h"
#include "nlohmann/json.hpp"

namespace sp::cli {
namespace {

absl::StatusOr<Vec3> ParseDirection(const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, ',');
  Vec3 d;
  bool ok = parts.size() == 3;
  for (size_t k = 0; ok && k < 3; ++k) ok = absl::SimpleAtod(parts[k], &d[static_cast<int>(k)]);
  if (!ok || !IsFinite(d) || SquaredNorm(d) == 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--direction '", text, "': expected three finite numbers x,y,z, not all 0"));
  }
  return Normalized(d);
}

absl::Status Run(const Args& args, std::ostream& out) {
  if (args.positional().size() != 1) {
    return absl::InvalidArgumentError("expected exactly one MESH file");
  }
  SP_ASSIGN_OR_RETURN(const ToolSpec tool, ParseToolOptions(args));
  const std::vector<std::string> texts = args.GetAll("direction");
  if (texts.empty()) return absl::InvalidArgumentError("at least one --direction x,y,z is required");
  std::vector<Vec3> directions;
  for (const std::string& t : texts) {
    SP_ASSIGN_OR_RETURN(const Vec3 d, ParseDirection(t));
    directions.push_back(d);
  }
  SP_ASSIGN_OR_RETURN(const PartLoadOptions load, ParsePartLoadOptions(args));
  SP_ASSIGN_OR_RETURN(const LoadedPart part, LoadPartFile(args.positional()[0], load));
  const TriangleMesh& mesh = part.loaded.mesh;
  SP_ASSIGN_OR_RETURN(const auto oracle, AccessibilityOracle::Build(mesh, tool));

  const int64_t faces = static_cast<int64_t>(mesh.faces.size());
  SP_ASSIGN_OR_RETURN(const auto rows, FaceAccessibility(*oracle, mesh, directions));

  if (args.Has("json")) {
    nlohmann::json j;
    j["faces"] = faces;
    j["directions"] = nlohmann::json::array();
    for (const Vec3& d : directions) j["directions"].push_back({d.x, d.y, d.z});
    j["accessible"] = nlohmann::json::array();
    for (const auto& row : rows) {
      nlohmann::json r = nlohmann::json::array();
      for (uint8_t a : row) r.push_back(static_cast<int>(a));
      j["accessible"].push_back(std::move(r));
    }
    // STEP: the B-rep face (FreeCAD name) of every triangle, so rows can be read per CAD face.
    if (part.source.has_cad_faces()) {
      nlohmann::json names = nlohmann::json::array();
      for (int32_t f : part.source.triangle_face) names.push_back(CadFaceName(f));
      j["cad_face"] = std::move(names);
    }
    out << j.dump() << "\n";
    return absl::OkStatus();
  }
  out << args.positional()[0] << ": " << faces << " faces, tool radius " << tool.radius
      << (tool.length > 0 ? absl::StrCat(", length ", tool.length) : "")
      << (tool.holder_radius > 0 ? absl::StrCat(", holder radius ", tool.holder_radius) : "") << ", tolerance "
      << oracle->tolerance() << "\n";
  for (size_t k = 0; k < directions.size(); ++k) {
    int64_t count = 0;
    for (uint8_t a : rows[k]) count += a;
    out << "  direction " << k << " (" << directions[k].x << ", " << directions[k].y << ", " << directions[k].z
        << "): " << count << " of " << faces << " faces accessible\n";
  }
  out << (part.source.has_cad_faces() ? "face cad_face" : "face");
  for (size_t k = 0; k < directions.size(); ++k) out << " d" << k;
  out << "\n";
  for (int64_t f = 0; f < faces; ++f) {
    out << f;
    if (part.source.has_cad_faces()) out << ' ' << CadFaceName(part.source.triangle_face[f]);
    for (const auto& row : rows) out << ' ' << static_cast<int>(row[f]);
    out << "\n";
  }
  return absl::OkStatus();
}

}  // namespace

int RunAccess(const CommandArgs& argv) {
  OptionSpec spec{{"direction"}, {"json"}};
  spec.with_value.insert(ToolOptionsWithValue().begin(), ToolOptionsWithValue().end());
  spec.with_value.insert(PartOptionsWithValue().begin(), PartOptionsWithValue().end());
  spec.switches.insert(PartOptionSwitches().begin(), PartOptionSwitches().end());
  auto args = Args::Parse(argv, spec);
  if (!args.ok()) return ReportError("access", args.status());
  const absl::Status status = Run(*args, std::cout);
  return status.ok() ? 0 : ReportError("access", status);
}

}  // namespace sp::cli
