#include "client/plan_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/mesh_json.h"
#include "core/common/angles.h"

namespace sp::cli {
namespace {

nlohmann::json VecList(const std::vector<Vec3>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const Vec3& d : v) out.push_back(ToJson(d));
  return out;
}

// The placeholder of array k as a JSON string value, and its text in j.dump() (a control
// character is written as \u0001).
constexpr char kPlaceholderStart[] = "\"\\u0001sp-array-";
constexpr char kPlaceholderEnd[] = "\\u0001\"";

}  // namespace

nlohmann::json SplicedArrays::Hold(const std::vector<int32_t>& values) {
  arrays_.push_back(&values);
  return absl::StrCat("\x01sp-array-", arrays_.size() - 1, "\x01");
}

bool SplicedArrays::Dump(const nlohmann::json& j, std::string* out) const {
  const std::string tree = j.dump(1);
  const size_t start_size = sizeof(kPlaceholderStart) - 1;
  const size_t end_size = sizeof(kPlaceholderEnd) - 1;
  // Where each array goes, and its indentation: that of the line it is on (dump(1) indents a
  // value's elements one deeper and its closing bracket as deep as that line).
  struct Site {
    size_t begin, end, indent;
  };
  std::vector<Site> sites(arrays_.size(), {std::string::npos, 0, 0});
  size_t total = tree.size();
  for (size_t at = tree.find(kPlaceholderStart); at != std::string::npos; at = tree.find(kPlaceholderStart, at + 1)) {
    const size_t digits = at + start_size;
    const size_t close = tree.find(kPlaceholderEnd, digits);
    if (close == std::string::npos) return false;
    size_t k = 0;
    if (close == digits || !absl::SimpleAtoi(absl::string_view(tree).substr(digits, close - digits), &k) ||
        k >= arrays_.size() || sites[k].begin != std::string::npos) {
      return false;
    }
    const size_t line = tree.rfind('\n', at);
    const size_t line_start = line == std::string::npos ? 0 : line + 1;
    size_t indent = 0;
    while (tree[line_start + indent] == ' ') ++indent;
    sites[k] = {at, close + end_size, indent};
    total += 8 * arrays_[k]->size() + 4 * indent;
  }
  std::vector<size_t> order;
  for (size_t k = 0; k < sites.size(); ++k) {
    if (sites[k].begin == std::string::npos) return false;
    order.push_back(k);
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return sites[a].begin < sites[b].begin; });
  out->clear();
  out->reserve(total);
  size_t copied = 0;
  for (size_t k : order) {
    const Site& site = sites[k];
    out->append(tree, copied, site.begin - copied);
    const std::vector<int32_t>& values = *arrays_[k];
    if (values.empty()) {
      out->append("[]");
    } else {
      const std::string element_indent(site.indent + 1, ' ');
      out->append("[\n");
      char digits[16];
      for (size_t i = 0; i < values.size(); ++i) {
        out->append(element_indent);
        out->append(digits, std::to_chars(digits, digits + sizeof(digits), values[i]).ptr);
        out->append(i + 1 < values.size() ? ",\n" : "\n");
      }
      out->append(site.indent, ' ');
      out->push_back(']');
    }
    copied = site.end;
  }
  out->append(tree, copied, std::string::npos);
  return true;
}

nlohmann::json PlanJson(const SetupPlan& plan, const PlanOptions& options, SplicedArrays* arrays) {
  auto list = [&](const std::vector<int32_t>& values) -> nlohmann::json {
    if (arrays != nullptr) return arrays->Hold(values);
    return values;
  };
  nlohmann::json setups = nlohmann::json::array();
  for (size_t k = 0; k < plan.setups.size(); ++k) {
    const Setup& s = plan.setups[k];
    nlohmann::json patches = nlohmann::json::array();
    for (const Patch& p : s.patches) {
      patches.push_back({{"face_count", p.face_count}, {"area", p.area}, {"faces", list(p.faces)}});
    }
    nlohmann::json j = {{"index", k},
                        {"direction", ToJson(s.direction)},
                        {"rotation_to_z", s.rotation},
                        {"quaternion_wxyz", s.quaternion},
                        {"face_count", s.face_count},
                        {"area", s.area},
                        {"mean_angle_deg", s.mean_angle * kRadToDeg},
                        {"max_angle_deg", s.max_angle * kRadToDeg},
                        {"patch_count", s.patches.size()},
                        {"patches", patches},
                        {"nearest_axis", s.nearest_axis},
                        {"axis_angle_deg", s.axis_angle * kRadToDeg},
                        {"frame_direction", s.frame_direction},
                        {"exclusive_face_count", s.exclusive_face_count},
                        {"exclusive_area", s.exclusive_area},
                        {"exclusive_faces", list(s.exclusive_faces)}};
    if (options.stepover > 0) j["max_scallop_height"] = s.max_scallop_height;
    setups.push_back(std::move(j));
  }
  const PartFrame& pf = plan.part_frame;
  const nlohmann::json part_frame = {
      {"x", ToJson(pf.x)}, {"y", ToJson(pf.y)}, {"z", ToJson(pf.z)}, {"from_planar_faces", pf.from_planar_faces}};
  nlohmann::json clusters = nlohmann::json::array();
  for (const GaussCluster& c : plan.clusters) {
    clusters.push_back({{"normal", ToJson(c.normal)}, {"weight", c.weight}, {"setup", c.setup}});
  }
  nlohmann::json alternatives = nlohmann::json::array();
  for (const PlanAlternative& a : plan.alternatives) {
    nlohmann::json angles = nlohmann::json::array();
    for (double x : a.axis_angles) angles.push_back(x * kRadToDeg);
    alternatives.push_back({{"directions", VecList(a.directions)},
                            {"nearest_axes", a.nearest_axes},
                            {"axis_angles_deg", angles},
                            {"frame_directions", a.frame_directions},
                            {"assigned_area", a.assigned_area},
                            {"coverage", a.coverage},
                            {"served_quality", a.served_quality}});
  }
  nlohmann::json timings = nlohmann::json::object();
  for (const StageTiming& t : plan.stats.timings) timings[t.stage] = t.seconds;
  nlohmann::json out = {
      {"tool",
       {{"radius", options.tool.radius},
        {"length", options.tool.length},
        {"holder_radius", options.tool.holder_radius}}},
      {"setups", setups},
      {"part_frame", part_frame},
      {"face_setup", list(plan.face_setup)},
      {"objective", plan.objective},
      {"served_quality", plan.served_quality},
      {"total_area", plan.total_area},
      {"assigned_area", plan.assigned_area},
      {"coverage", plan.coverage},
      {"unreachable_area", plan.unreachable_area},
      {"unreachable_faces", list(plan.unreachable_faces)},
      {"reachable_area", plan.reachable_area},
      {"auto_setups", options.auto_setups},
      {"selection_note", plan.selection_note},
      {"alternatives", alternatives},
      {"unrefined",
       {{"directions", VecList(plan.unrefined_directions)},
        {"served_quality", plan.unrefined_served_quality},
        {"coverage", plan.unrefined_coverage}}},
      {"mhp", {{"feasible", plan.mhp_feasible}, {"note", plan.mhp_note}, {"clusters", clusters}}},
      {"stats",
       {{"faces", plan.stats.faces},
        {"valid_faces", plan.stats.valid_faces},
        {"samples", plan.stats.samples},
        {"clusters", plan.stats.clusters},
        {"directions", plan.stats.directions},
        {"rays", plan.stats.rays},
        {"timings_s", timings}}},
  };
  if (options.stepover > 0) {
    out["stepover"] = options.stepover;
    out["face_scallop_height"] = plan.face_scallop_height;
  }
  return out;
}

std::string PlanSummary(const SetupPlan& plan, const PlanOptions& options, const std::string& mesh_name) {
  std::string out = absl::StrFormat("%s: %d faces (%d valid), tool radius %g", mesh_name, plan.stats.faces,
                                    plan.stats.valid_faces, options.tool.radius);
  if (options.tool.length > 0) absl::StrAppendFormat(&out, ", length %g", options.tool.length);
  const PartFrame& pf = plan.part_frame;
  absl::StrAppendFormat(&out,
                        "\npart axes (file coordinates, %s): X (%+.4f, %+.4f, %+.4f)  Y (%+.4f, %+.4f, %+.4f)  "
                        "Z (%+.4f, %+.4f, %+.4f)",
                        pf.from_planar_faces ? "from its largest planar faces" : "no planar faces: the file's axes",
                        pf.x.x, pf.x.y, pf.x.z, pf.y.x, pf.y.y, pf.y.z, pf.z.x, pf.z.y, pf.z.z);
  out += "\n\n";
  for (size_t k = 0; k < plan.setups.size(); ++k) {
    const Setup& s = plan.setups[k];
    absl::StrAppendFormat(&out,
                          "setup %d  direction (%+.4f, %+.4f, %+.4f)\n"
                          "         %d faces, area %.6g (%.1f%% of the part), %d patch%s\n"
                          "         angle to normals: mean %.1f deg, max %.1f deg\n",
                          k + 1, s.direction.x, s.direction.y, s.direction.z, s.face_count, s.area,
                          plan.total_area > 0 ? 100.0 * s.area / plan.total_area : 0.0, s.patches.size(),
                          s.patches.size() == 1 ? "" : "es", s.mean_angle * kRadToDeg, s.max_angle * kRadToDeg);
    if (options.stepover > 0) {
      absl::StrAppendFormat(&out, "         max scallop height %.4g at stepover %g\n", s.max_scallop_height,
                            options.stepover);
    }
    absl::StrAppendFormat(&out, "         nearest part axis %s at %.1f deg%s\n", s.nearest_axis,
                          s.axis_angle * kRadToDeg,
                          s.frame_direction ? " (a frame direction: part axis or large planar-face normal)" : "");
    if (k >= 2 || options.auto_setups) {
      absl::StrAppendFormat(&out, "         needed for %d faces (area %.6g) no other setup reaches\n",
                            s.exclusive_face_count, s.exclusive_area);
    }
    absl::StrAppendFormat(&out, "         turn the part by quaternion (w x y z) %.4f %.4f %.4f %.4f to face +Z\n",
                          s.quaternion[0], s.quaternion[1], s.quaternion[2], s.quaternion[3]);
  }
  int64_t unassigned = 0, invalid = 0;
  for (int32_t s : plan.face_setup) {
    unassigned += s == kUnassignedFace;
    invalid += s == kInvalidFace;
  }
  absl::StrAppendFormat(&out, "\ncoverage %.2f%% of the area; %d faces unassigned", 100.0 * plan.coverage, unassigned);
  if (!plan.unreachable_faces.empty()) {
    absl::StrAppendFormat(&out, " (%d of them, area %.6g, unreachable from any direction with this tool)",
                          plan.unreachable_faces.size(), plan.unreachable_area);
  }
  if (invalid > 0) absl::StrAppendFormat(&out, "; %d invalid (degenerate or duplicate) faces skipped", invalid);
  absl::StrAppendFormat(&out, "\nobjective E %.6g, served quality Q %.6g (%.4f of the area)", plan.objective,
                        plan.served_quality, plan.total_area > 0 ? plan.served_quality / plan.total_area : 0.0);
  if (options.refine && plan.unrefined_served_quality != plan.served_quality) {
    absl::StrAppendFormat(&out, "; before local refinement Q %.6g, coverage %.2f%%", plan.unrefined_served_quality,
                          100.0 * plan.unrefined_coverage);
  }
  out += "\n";
  if (plan.reachable_area > 0) {
    absl::StrAppendFormat(
        &out, "reachable from some direction with this tool: %.2f%% of the area; the setups reach %.2f%% of that\n",
        100.0 * plan.reachable_area / plan.total_area, 100.0 * plan.assigned_area / plan.reachable_area);
  }
  if (!plan.mhp_feasible) absl::StrAppendFormat(&out, "note: %s\n", plan.mhp_note);
  for (size_t k = 0; k < plan.alternatives.size(); ++k) {
    const PlanAlternative& a = plan.alternatives[k];
    absl::StrAppendFormat(&out, "%s %d: coverage %.2f%%, Q %.6g, directions", k == 0 ? "plan" : "alternative", k + 1,
                          100.0 * a.coverage, a.served_quality);
    for (size_t d = 0; d < a.directions.size(); ++d) {
      absl::StrAppendFormat(&out, " (%+.3f, %+.3f, %+.3f) [%s %.1f deg]", a.directions[d].x, a.directions[d].y,
                            a.directions[d].z, a.nearest_axes[d], a.axis_angles[d] * kRadToDeg);
    }
    out += "\n";
  }
  double total_s = 0;
  for (const auto& t : plan.stats.timings) total_s += t.seconds;
  absl::StrAppendFormat(&out, "%d samples, %d clusters, %d directions, %d rays, %.2f s\n", plan.stats.samples,
                        plan.stats.clusters, plan.stats.directions, plan.stats.rays, total_s);
  return out;
}

}  // namespace sp::cli
