#include "client/part_options.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "app/users_file.h"
#include "client/mesh_json.h"
#include "core/common/angles.h"
#include "core/common/status_macros.h"

namespace sp::cli {
namespace {}  // namespace

const std::set<std::string>& PartOptionsWithValue() {
  static const std::set<std::string> names{"weld-tolerance", "deflection", "angular-deflection", "solid"};
  return names;
}

const std::set<std::string>& PartOptionSwitches() {
  static const std::set<std::string> names{"all-solids"};
  return names;
}

absl::StatusOr<PartLoadOptions> ParsePartLoadOptions(const Args& args) {
  PartLoadOptions o = app::UsersOwnFileOptions();
  SP_ASSIGN_OR_RETURN(o.mesh.weld.relative_tolerance, args.GetDouble("weld-tolerance", 0.0));
  SP_ASSIGN_OR_RETURN(o.step.deflection, args.GetDouble("deflection", 0.0));
  if (args.Has("deflection") && !(o.step.deflection > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("--deflection: ", o.step.deflection, " must be > 0"));
  }
  SP_ASSIGN_OR_RETURN(o.step.angular_deflection_deg,
                      args.GetDouble("angular-deflection", kDefaultAngularDeflectionDeg));
  SP_ASSIGN_OR_RETURN(const int64_t solid, args.GetInt("solid", 0));
  if (args.Has("solid") && (solid < 1 || solid > 1'000'000)) {
    return absl::InvalidArgumentError(absl::StrCat("--solid: ", solid, " must be a solid index >= 1"));
  }
  o.step.solid = static_cast<int>(solid);
  o.step.all_solids = args.Has("all-solids");
  SP_RETURN_IF_ERROR(ValidateStepOptions(o.step));
  return o;
}

nlohmann::json PartSourceJson(const PartSource& s) {
  nlohmann::json solids = nlohmann::json::array();
  for (const CadSolid& solid : s.solids) {
    solids.push_back({{"index", solid.index},
                      {"name", solid.name},
                      {"faces", solid.faces},
                      {"bbox_min", ToJson(solid.bounds.min)},
                      {"bbox_max", ToJson(solid.bounds.max)}});
  }
  nlohmann::json out = {{"format", s.format},
                        {"unit", s.unit.name},
                        {"unit_mm", s.unit.millimetres},
                        {"topology", CadTopologyName(s.topology)}};
  if (s.format == "step") {
    out["cad_faces"] = s.face_count;
    out["solids"] = solids;
    out["planned_solids"] = s.planned_solids;
    out["deflection"] = s.deflection;
    out["angular_deflection_deg"] = s.angular_deflection_rad * kRadToDeg;
    std::vector<std::string> empty;
    for (int32_t f : s.faces_without_triangles) empty.push_back(CadFaceName(f));
    out["faces_without_triangles"] = empty;
  }
  if (s.format == "3mf") out["mesh_objects"] = s.mesh_objects;
  out["note"] = s.note;
  return out;
}

nlohmann::json CadFacesJson(const std::vector<CadFaceResult>& faces) {
  nlohmann::json out = nlohmann::json::array();
  for (const CadFaceResult& f : faces) {
    out.push_back({{"name", CadFaceName(f.face)},
                   {"setup", f.setup},
                   {"split", f.split},
                   {"area", f.area},
                   {"triangles", f.triangles},
                   {"area_per_setup", f.area_per_setup},
                   {"unassigned_area", f.unassigned_area}});
  }
  return out;
}

std::string PartSourceSummary(const PartSource& s) {
  if (s.format != "step" && s.format != "3mf") return "";
  std::string out = absl::StrFormat("%s file, unit %s", s.format, s.unit.name.empty() ? "?" : s.unit.name);
  if (s.format == "step") {
    absl::StrAppendFormat(&out, "; %d B-rep faces", s.face_count);
    if (s.topology == CadTopology::kSolid && !s.planned_solids.empty()) {
      absl::StrAppendFormat(&out, " of solid %d (of %d)", s.planned_solids[0], s.solids.size());
    } else if (s.topology == CadTopology::kSolids) {
      absl::StrAppendFormat(&out, " of all %d solids", s.solids.size());
    }
    absl::StrAppendFormat(&out, "; deflection %.4g, angular %.3g deg", s.deflection,
                          s.angular_deflection_rad * kRadToDeg);
  } else {
    absl::StrAppendFormat(&out, "; %d mesh objects", s.mesh_objects);
  }
  out += "\n";
  if (!s.note.empty()) absl::StrAppend(&out, "note: ", s.note, "\n");
  return out;
}

std::string CadFacesSummary(const std::vector<CadFaceResult>& faces) {
  if (faces.empty()) return "";
  std::string out = "\nB-rep faces (FreeCAD names):\n";
  for (const CadFaceResult& f : faces) {
    absl::StrAppendFormat(&out, "  %-8s ", CadFaceName(f.face));
    if (f.setup < 0) {
      absl::StrAppendFormat(&out, "no setup    ");
    } else {
      absl::StrAppendFormat(&out, "setup %-2d%s ", f.setup + 1, f.split ? " +" : "  ");
    }
    absl::StrAppendFormat(&out, " area %-10.6g %5d triangles", f.area, f.triangles);
    if (f.split) {
      out += "  split:";
      for (size_t s = 0; s < f.area_per_setup.size(); ++s) {
        if (f.area_per_setup[s] > 0)
          absl::StrAppendFormat(&out, " setup %d %.1f%%", s + 1, 100 * f.area_per_setup[s] / f.area);
      }
    }
    if (f.unassigned_area > 0) absl::StrAppendFormat(&out, "  unassigned %.1f%%", 100 * f.unassigned_area / f.area);
    out += "\n";
  }
  return out;
}

}  // namespace sp::cli
