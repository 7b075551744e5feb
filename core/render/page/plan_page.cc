#include "core/render/page/plan_page.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "core/common/angles.h"
#include "core/plan/setup_geometry.h"
#include "core/render/page/base64.h"
#include "core/render/plan_render.h"
#include "nlohmann/json.hpp"

// Embedded at build time by embed_text.cmake (CMakeLists.txt of this folder).
extern const char sp_page_three_js[];
extern const size_t sp_page_three_js_size;
extern const char sp_page_template[];
extern const size_t sp_page_template_size;
extern const char sp_page_script[];
extern const size_t sp_page_script_size;

namespace sp {
namespace {

// face_setup travels as int8.
constexpr size_t kMaxPageSetups = 127;

// Little-endian bytes of a typed array (the page reads them with Float32Array etc.; every browser
// that runs WebGL is little-endian, and so are the hosts we build for).
template <typename T>
std::string Buffer(const std::vector<T>& values) {
  static_assert(std::numeric_limits<T>::is_specialized);
  return Base64Encode(values.data(), values.size() * sizeof(T));
}

nlohmann::json ColorJson(const Rgb& c) { return {c[0], c[1], c[2]}; }
nlohmann::json VecJson(const Vec3& v) { return {v.x, v.y, v.z}; }

std::string HtmlEscape(const std::string& text) {
  return absl::StrReplaceAll(text, {{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}, {"\"", "&quot;"}, {"'", "&#39;"}});
}

absl::Status CheckPlan(const TriangleMesh& mesh, const SetupPlan& plan, const PlanPageOptions& options) {
  const size_t faces = mesh.faces.size();
  if (plan.face_setup.size() != faces) {
    return absl::InvalidArgumentError(absl::StrCat("html page: plan.face_setup has ", plan.face_setup.size(),
                                                   " entries, the mesh ", faces, " faces"));
  }
  if (!options.triangle_cad_face.empty() && options.triangle_cad_face.size() != faces) {
    return absl::InvalidArgumentError(absl::StrCat(
        "html page: triangle_cad_face has ", options.triangle_cad_face.size(), " entries, the mesh ", faces, " faces"));
  }
  if (plan.setups.size() > kMaxPageSetups) {
    return absl::InvalidArgumentError(
        absl::StrCat("html page: ", plan.setups.size(), " setups, at most ", kMaxPageSetups, " can be shown"));
  }
  const auto setups = static_cast<int32_t>(plan.setups.size());
  for (size_t f = 0; f < faces; ++f) {
    const int32_t s = plan.face_setup[f];
    if (s >= setups || (s < 0 && s != kUnassignedFace && s != kInvalidFace)) {
      return absl::InvalidArgumentError(
          absl::StrCat("html page: face ", f, " has setup ", s, " (the plan has ", setups, " setups)"));
    }
  }
  for (int32_t f : plan.unreachable_faces) {
    if (f < 0 || static_cast<size_t>(f) >= faces) {
      return absl::InvalidArgumentError(absl::StrCat("html page: unreachable face ", f, " is out of range"));
    }
  }
  return absl::OkStatus();
}

// The ranked alternatives (plan.alternatives, best first): per direction its spindle rotation
// (as Setup::rotation) and nearest part axis; `is_plan` marks the one that is the plan itself.
// They carry no per-face setups: the page shows their axes, views and figures.
nlohmann::json AlternativesJson(const SetupPlan& plan) {
  nlohmann::json out = nlohmann::json::array();
  for (const PlanAlternative& a : plan.alternatives) {
    nlohmann::json setups = nlohmann::json::array();
    bool is_plan = a.directions.size() == plan.setups.size();
    for (size_t d = 0; d < a.directions.size(); ++d) {
      nlohmann::json s = {{"direction", VecJson(a.directions[d])}, {"rotation_to_z", RotationToPlusZ(a.directions[d])}};
      if (d < a.nearest_axes.size()) s["nearest_axis"] = a.nearest_axes[d];
      if (d < a.axis_angles.size()) s["axis_angle_deg"] = a.axis_angles[d] * kRadToDeg;
      setups.push_back(std::move(s));
      is_plan = is_plan && a.directions[d] == plan.setups[d].direction;
    }
    out.push_back(
        {{"setups", setups},
         {"is_plan", is_plan},
         {"summary",
          {{"coverage", a.coverage}, {"served_quality", a.served_quality}, {"assigned_area", a.assigned_area}}}});
  }
  return out;
}

// Everything the page's script reads (plan_page.js, `data`): docs/USAGE.md lists the fields.
nlohmann::json PageData(const TriangleMesh& mesh, const SetupPlan& plan, const PlanPageOptions& options) {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi = -lo;
  for (const Vec3& v : mesh.vertices) {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
  }
  if (mesh.vertices.empty()) lo = hi = Vec3{0, 0, 0};
  // Float32 positions about the box centre keep their precision for parts far from the origin.
  const Vec3 origin = (lo + hi) * 0.5;
  std::vector<float> positions;
  positions.reserve(3 * mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) {
    const Vec3 p = v - origin;
    positions.insert(positions.end(), {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  }
  std::vector<uint32_t> indices;
  indices.reserve(3 * mesh.faces.size());
  for (const Face& t : mesh.faces) {
    for (int32_t i : t) indices.push_back(static_cast<uint32_t>(i));
  }
  std::vector<int8_t> face_setup(plan.face_setup.begin(), plan.face_setup.end());
  std::vector<uint32_t> unreachable(plan.unreachable_faces.begin(), plan.unreachable_faces.end());

  nlohmann::json setups = nlohmann::json::array();
  nlohmann::json colors = nlohmann::json::array();
  for (size_t k = 0; k < plan.setups.size(); ++k) {
    const Setup& s = plan.setups[k];
    nlohmann::json j = {{"index", k},
                        {"direction", VecJson(s.direction)},
                        {"rotation_to_z", s.rotation},
                        {"quaternion_wxyz", s.quaternion},
                        {"face_count", s.face_count},
                        {"area", s.area},
                        {"patch_count", s.patches.size()},
                        {"mean_angle_deg", s.mean_angle * kRadToDeg},
                        {"max_angle_deg", s.max_angle * kRadToDeg}};
    if (options.stepover > 0) j["max_scallop_height"] = s.max_scallop_height;
    if (!s.nearest_axis.empty()) {
      j["nearest_axis"] = s.nearest_axis;
      j["axis_angle_deg"] = s.axis_angle * kRadToDeg;
    }
    setups.push_back(std::move(j));
    colors.push_back(ColorJson(SetupColor(static_cast<int32_t>(k))));
  }
  int64_t unassigned = 0, invalid = 0;
  for (int32_t s : plan.face_setup) {
    unassigned += s == kUnassignedFace;
    invalid += s == kInvalidFace;
  }
  nlohmann::json summary = {{"faces", mesh.faces.size()},
                            {"valid_faces", plan.stats.valid_faces},
                            {"coverage", plan.coverage},
                            {"served_quality", plan.served_quality},
                            {"objective", plan.objective},
                            {"total_area", plan.total_area},
                            {"assigned_area", plan.assigned_area},
                            {"unassigned_faces", unassigned},
                            {"unreachable_faces", plan.unreachable_faces.size()},
                            {"unreachable_area", plan.unreachable_area},
                            {"invalid_faces", invalid},
                            {"tool_radius", options.tool_radius},
                            {"mhp_feasible", plan.mhp_feasible},
                            {"mhp_note", plan.mhp_note}};
  if (options.stepover > 0) summary["stepover"] = options.stepover;
  // The part's own axes, which the setups' nearest axes name (file coordinates).
  summary["part_frame"] = {{"x", VecJson(plan.part_frame.x)},
                           {"y", VecJson(plan.part_frame.y)},
                           {"z", VecJson(plan.part_frame.z)},
                           {"from_planar_faces", plan.part_frame.from_planar_faces}};

  nlohmann::json data = {
      {"format", 1},
      {"title", options.title},
      {"vertex_count", mesh.vertices.size()},
      {"face_count", mesh.faces.size()},
      {"origin", VecJson(origin)},
      {"diagonal", Norm(hi - lo)},
      {"positions_f32", Buffer(positions)},
      {"indices_u32", Buffer(indices)},
      {"face_setup_i8", Buffer(face_setup)},
      {"unreachable_u32", Buffer(unreachable)},
      {"colors",
       {{"setups", colors},
        {"unassigned", ColorJson(SetupColor(kUnassignedFace))},
        {"unreachable", ColorJson(UnreachableColor())},
        {"invalid", ColorJson(SetupColor(kInvalidFace))}}},
      {"setups", setups},
      {"summary", summary},
      {"alternatives", AlternativesJson(plan)},
  };
  if (options.stepover > 0 && plan.face_scallop_height.size() == mesh.faces.size()) {
    std::vector<float> scallop(plan.face_scallop_height.begin(), plan.face_scallop_height.end());
    data["face_scallop_f32"] = Buffer(scallop);
  }
  if (!options.triangle_cad_face.empty()) data["cad_face_i32"] = Buffer(options.triangle_cad_face);
  return data;
}

// The template with every "@SP_NAME@" marker replaced by fills[NAME], in one pass so that no
// filled text (a title, say) is scanned for markers itself.
std::string FillTemplate(absl::string_view page, const std::vector<std::pair<std::string, std::string>>& fills) {
  std::string out;
  out.reserve(page.size() + 1024);
  size_t at = 0;
  while (true) {
    const size_t start = page.find("@SP_", at);
    const size_t end = start == absl::string_view::npos ? start : page.find('@', start + 1);
    if (end == absl::string_view::npos) break;
    const absl::string_view name = page.substr(start + 4, end - start - 4);
    const auto fill =
        std::find_if(fills.begin(), fills.end(), [&](const auto& f) { return absl::string_view(f.first) == name; });
    out.append(page.data() + at, (fill == fills.end() ? end + 1 : start) - at);
    if (fill != fills.end()) out += fill->second;
    at = end + 1;
  }
  out.append(page.data() + at, page.size() - at);
  return out;
}

}  // namespace

bool PlanPageAvailable() { return sp_page_three_js_size > 0; }

absl::StatusOr<std::string> PlanPageHtml(const TriangleMesh& mesh, const SetupPlan& plan,
                                         const PlanPageOptions& options) {
  if (!PlanPageAvailable()) {
    return absl::FailedPreconditionError(
        "html page: this build has no three.js embedded (it was configured with -DSP_HTML=OFF; run "
        "scripts/install-deps.sh, then reconfigure with -DSP_HTML=ON and rebuild; docs/USAGE.md)");
  }
  if (absl::Status s = CheckPlan(mesh, plan, options); !s.ok()) return s;
  // No "<" at all inside the JSON's <script> element (so no "</script" or "<!--" can end or
  // escape it): outside strings JSON has none, inside strings "\u003c" means the same.
  // Invalid UTF-8 (a file name in another encoding) becomes U+FFFD rather than an exception.
  const std::string json = PageData(mesh, plan, options).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  const std::string data = absl::StrReplaceAll(json, {{"<", "\\u003c"}});
  const std::string title = HtmlEscape(options.title.empty() ? "setup plan" : options.title);
  // The CommonJS build of three.js, run as a classic script with `exports` bound to window.THREE.
  std::string three = absl::StrCat("var THREE = {};\n(function (exports) {\n",
                                   absl::string_view(sp_page_three_js, sp_page_three_js_size), "\n})(THREE);");
  std::string page = FillTemplate(absl::string_view(sp_page_template, sp_page_template_size),
                                  {{"TITLE", title},
                                   {"PLAN_DATA", data},
                                   {"THREE_JS", std::move(three)},
                                   {"PAGE_SCRIPT", std::string(sp_page_script, sp_page_script_size)}});
  return page;
}

}  // namespace sp
