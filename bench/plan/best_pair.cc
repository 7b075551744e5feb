// best_pair: the exhaustive reference of docs/QUALITY.md.
//   best_pair PART --tool-radius R [--weld-tolerance T] [--candidates N] [--circle-step-deg S]
//             [--all-solids]
//             [--coverage-tolerance F]
//             [--direction x,y,z ...] [--plan PLAN.json] [--json OUT.json]
// Scores every pair of candidate directions (the part's axes, its large planar normals, the great
// circles perpendicular to them every S degrees (default 5), and N evenly spread directions) exactly on every valid
// face, and prints the best pair: the most area covered, then the most Q among the pairs within F (default 0.25 %) of
// the area of that coverage.
// --direction (repeatable) or --plan (the "setups" of a `setup-planner plan --json` file) are
// scored on the same table with the same sums. The "frame pair" is the best pair of the part's
// axes and planar normals among those within the coverage tolerance and 99 % of the best Q. Exit status 1 with a
// message on bad input.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "app/users_file.h"
#include "bench/plan/best_pair_search.h"
#include "bench/plan/candidate_directions.h"
#include "bench/plan/face_reach_table.h"
#include "client/command.h"
#include "core/cad/load_part.h"
#include "core/common/field_error.h"
#include "core/common/status_macros.h"
#include "core/mesh/load_mesh.h"
#include "core/visibility/accessibility_oracle.h"
#include "nlohmann/json.hpp"

namespace sp::reference {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

struct Options {
  std::string mesh;
  double tool_radius = -1;
  double weld_tolerance = 0;
  int candidates = 300;
  double coverage_tolerance = 0.0025;
  double circle_step_deg = 5;
  std::vector<Vec3> directions;
  std::string plan;
  std::string json;
  bool all_solids = false;  // a STEP file of several solids, planned together (the CLI's --all-solids)
};

absl::StatusOr<double> ParseDouble(const std::string& name, const std::string& text) {
  double v;
  if (!absl::SimpleAtod(text, &v) || !std::isfinite(v)) {
    return absl::InvalidArgumentError(absl::StrCat("--", name, " '", text, "' is not a finite number"));
  }
  return v;
}

absl::StatusOr<Vec3> ParseDirection(const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, ',');
  Vec3 d;
  bool ok = parts.size() == 3;
  for (size_t k = 0; ok && k < 3; ++k) ok = absl::SimpleAtod(parts[k], &d[static_cast<int>(k)]);
  if (!ok || !IsFinite(d) || SquaredNorm(d) == 0.0) {
    return absl::InvalidArgumentError(absl::StrCat("--direction '", text, "': expected x,y,z, finite, not all 0"));
  }
  return Normalized(d);
}

absl::StatusOr<Options> ParseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) {
      if (!o.mesh.empty()) return absl::InvalidArgumentError(absl::StrCat("a second PART '", arg, "'"));
      o.mesh = arg;
      continue;
    }
    const std::string name = arg.substr(2);
    if (name == "all-solids") {
      o.all_solids = true;
      continue;
    }
    if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat(arg, " needs a value"));
    const std::string value = argv[++i];
    if (name == "tool-radius") {
      SP_ASSIGN_OR_RETURN(o.tool_radius, ParseDouble(name, value));
    } else if (name == "weld-tolerance") {
      SP_ASSIGN_OR_RETURN(o.weld_tolerance, ParseDouble(name, value));
    } else if (name == "circle-step-deg") {
      SP_ASSIGN_OR_RETURN(o.circle_step_deg, ParseDouble(name, value));
      if (o.circle_step_deg != 0 && !(o.circle_step_deg >= 0.5 && o.circle_step_deg <= 180)) {
        return absl::InvalidArgumentError("--circle-step-deg must be 0 (none) or in [0.5, 180]");
      }
    } else if (name == "coverage-tolerance") {
      SP_ASSIGN_OR_RETURN(o.coverage_tolerance, ParseDouble(name, value));
    } else if (name == "candidates") {
      if (!absl::SimpleAtoi(value, &o.candidates) || o.candidates < 0 || o.candidates > 5000) {
        return absl::InvalidArgumentError(absl::StrCat("--candidates '", value, "' is not in 0..5000"));
      }
    } else if (name == "direction") {
      SP_ASSIGN_OR_RETURN(const Vec3 d, ParseDirection(value));
      o.directions.push_back(d);
    } else if (name == "plan") {
      o.plan = value;
    } else if (name == "json") {
      o.json = value;
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unknown option ", arg));
    }
  }
  if (o.mesh.empty()) return absl::InvalidArgumentError("expected a PART file (mesh, STEP or 3MF)");
  if (!(o.tool_radius >= 0)) return absl::InvalidArgumentError("--tool-radius R >= 0 is required");
  if (!(o.coverage_tolerance >= 0 && o.coverage_tolerance < 1)) {
    return absl::InvalidArgumentError("--coverage-tolerance must be in [0, 1)");
  }
  return o;
}

// The setup directions of a `setup-planner plan --json` file.
absl::StatusOr<std::vector<Vec3>> PlanDirections(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.contains("setups") || !j["setups"].is_array()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a plan JSON (no \"setups\" array)"));
  }
  std::vector<Vec3> out;
  for (const auto& s : j["setups"]) {
    const auto& d = s.contains("direction") ? s["direction"] : nlohmann::json();
    if (!d.is_array() || d.size() != 3 || !d[0].is_number() || !d[1].is_number() || !d[2].is_number()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": setup ", out.size(), " has no direction [x, y, z]"));
    }
    const Vec3 v{d[0].get<double>(), d[1].get<double>(), d[2].get<double>()};
    if (!IsFinite(v) || SquaredNorm(v) == 0) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": setup ", out.size(), " direction is zero"));
    }
    out.push_back(Normalized(v));
  }
  if (out.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no setups"));
  return out;
}

nlohmann::json SetJson(const FaceReachTable& table, const std::vector<int>& set, const Score& s) {
  nlohmann::json j;
  j["directions"] = nlohmann::json::array();
  j["axis_angles_deg"] = nlohmann::json::array();
  for (int k : set) {
    const Vec3& d = table.directions[k];
    j["directions"].push_back({d.x, d.y, d.z});
    j["axis_angles_deg"].push_back(AxisAngle(d) * kRadToDeg);
  }
  j["coverage"] = s.coverage_area / table.total_area;
  j["q"] = s.q / table.total_area;
  return j;
}

void PrintSet(const char* label, const FaceReachTable& table, const std::vector<int>& set, const Score& s) {
  std::printf("%s:", label);
  for (int k : set) {
    const Vec3& d = table.directions[k];
    std::printf(" (%.4f, %.4f, %.4f) [%.1f deg]", d.x, d.y, d.z, AxisAngle(d) * kRadToDeg);
  }
  std::printf("  coverage %.4f %%  Q %.6f\n", 100 * s.coverage_area / table.total_area, s.q / table.total_area);
}

absl::Status Run(const Options& o) {
  // Every input the CLI reads, as it reads them (STEP and 3MF too, with the CLI's default
  // tessellation), so the table scores the same triangles the plan was made on.
  PartLoadOptions load = app::UsersOwnFileOptions();
  load.mesh.weld.relative_tolerance = o.weld_tolerance;
  load.step.all_solids = o.all_solids;
  SP_ASSIGN_OR_RETURN(const LoadedPart part, LoadPartFile(o.mesh, load));
  const LoadedMesh& loaded = part.loaded;
  std::vector<Vec3> scored = o.directions;
  if (!o.plan.empty()) {
    SP_ASSIGN_OR_RETURN(const std::vector<Vec3> plan, PlanDirections(o.plan));
    scored.insert(scored.end(), plan.begin(), plan.end());
  }
  const std::vector<bool> valid = ValidFaceMask(loaded.report);
  const CandidateOptions candidate_options{.spread = o.candidates, .circle_step_deg = o.circle_step_deg};
  const int frame = static_cast<int>(FrameDirections(loaded.mesh, valid, candidate_options).size());
  std::vector<Vec3> directions = CandidateDirections(loaded.mesh, valid, candidate_options);
  const int candidates = static_cast<int>(directions.size());
  directions.insert(directions.end(), scored.begin(), scored.end());
  SP_ASSIGN_OR_RETURN(const auto oracle, AccessibilityOracle::Build(loaded.mesh, {.radius = o.tool_radius}));
  SP_ASSIGN_OR_RETURN(const FaceReachTable table, BuildFaceReachTable(*oracle, loaded.mesh, valid, directions));
  if (!(table.total_area > 0)) return absl::InvalidArgumentError(absl::StrCat(o.mesh, ": no valid face has area"));
  const BestPair best = SearchBestPair(table, o.coverage_tolerance, candidates);
  const PairScore frame_pair = SearchFramePair(table, best, frame, o.coverage_tolerance);

  std::printf("%s: %lld valid faces (%zu merged rows), tool radius %g, %d candidates, %lld pairs\n", o.mesh.c_str(),
              static_cast<long long>(table.faces), table.area.size(), o.tool_radius, candidates,
              static_cast<long long>(best.pairs));
  std::printf("reachable from some candidate: %.4f %%\n", 100 * table.reachable_area / table.total_area);
  PrintSet("most covering pair", table, {best.most_covering.first, best.most_covering.second},
           best.most_covering.score);
  PrintSet("best pair", table, {best.best.first, best.best.second}, best.best.score);
  if (frame_pair.first >= 0) {
    PrintSet("frame pair", table, {frame_pair.first, frame_pair.second}, frame_pair.score);
  } else {
    std::printf("frame pair: none of the %d axes and planar normals meets coverage and Q\n", frame);
  }
  std::vector<int> scored_set;
  for (size_t k = 0; k < scored.size(); ++k) scored_set.push_back(candidates + static_cast<int>(k));
  const Score given = ScoreSet(table, scored_set);
  if (!scored.empty()) PrintSet("given directions", table, scored_set, given);

  if (!o.json.empty()) {
    nlohmann::json j;
    j["mesh"] = o.mesh;
    j["tool_radius"] = o.tool_radius;
    j["weld_tolerance"] = o.weld_tolerance;
    j["faces"] = table.faces;
    j["candidates"] = candidates;
    j["coverage_tolerance"] = o.coverage_tolerance;
    j["total_area"] = table.total_area;
    j["reachable"] = table.reachable_area / table.total_area;
    j["max_coverage"] = best.max_coverage_area / table.total_area;
    j["most_covering"] =
        SetJson(table, {best.most_covering.first, best.most_covering.second}, best.most_covering.score);
    j["best"] = SetJson(table, {best.best.first, best.best.second}, best.best.score);
    j["frame_directions"] = frame;
    j["frame_pair"] = frame_pair.first < 0 ? nlohmann::json()
                                           : SetJson(table, {frame_pair.first, frame_pair.second}, frame_pair.score);
    if (!scored.empty()) j["scored"] = SetJson(table, scored_set, given);
    std::ofstream out(o.json);
    out << j.dump(2) << "\n";
    if (!out) return absl::InvalidArgumentError(absl::StrCat(o.json, ": cannot write"));
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace sp::reference

int main(int argc, char** argv) {
  const auto options = sp::reference::ParseOptions(argc, argv);
  absl::Status status = options.status();
  if (status.ok()) status = sp::reference::Run(*options);
  if (!status.ok()) {
    // Its options are the CLI's: a bad one is named by the CLI's flag.
    const std::string message(sp::SpellFields(status, sp::cli::CliFlagName).message());
    std::fprintf(stderr, "best_pair: %s\n", message.c_str());
    return 1;
  }
  return 0;
}
