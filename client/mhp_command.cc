// `setup-planner mhp INSTANCE.json [--algorithm sweep|brute] [--json]`: solves one maximum
// hemispherical partitioning instance (docs/MHP.md). Instance format:
//   {"normals": [[x,y,z], ...], "weights": [w, ...], "duals": [null | [[hx,hy,hz], ...], ...]}
// weights default to 1; duals are optional and a null entry is the default hemisphere dual.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/args.h"
#include "client/command.h"
#include "core/mhp/mhp.h"
#include "nlohmann/json.hpp"

namespace sp::cli {
namespace {

using nlohmann::json;

absl::StatusOr<Vec3> ReadVec3(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) {
    return absl::InvalidArgumentError(field + ": expected an array of 3 numbers");
  }
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) return absl::InvalidArgumentError(absl::StrCat(field, "[", k, "]: not a number"));
    v[k] = j[k].get<double>();
    if (!std::isfinite(v[k])) return absl::InvalidArgumentError(absl::StrCat(field, "[", k, "]: not finite"));
  }
  return v;
}

absl::StatusOr<MhpInstance> ParseInstance(const std::string& text, const std::string& path) {
  // nlohmann::json throws on malformed input; the exception stops here.
  json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return absl::InvalidArgumentError(path + ": not valid JSON");
  if (!doc.is_object()) return absl::InvalidArgumentError(path + ": expected a JSON object");
  if (!doc.contains("normals") || !doc["normals"].is_array()) {
    return absl::InvalidArgumentError(path + ": normals: missing or not an array");
  }
  MhpInstance instance;
  const json& normals = doc["normals"];
  for (size_t i = 0; i < normals.size(); ++i) {
    auto v = ReadVec3(normals[i], absl::StrCat("normals[", i, "]"));
    if (!v.ok()) return v.status();
    if (v->x == 0 && v->y == 0 && v->z == 0) {
      return absl::InvalidArgumentError(absl::StrCat("normals[", i, "]: zero vector"));
    }
    const Vec3 n = Normalized(*v);
    if (!IsFinite(n) || Norm(n) == 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("normals[", i, "]: cannot be normalised"));
    }
    instance.normals.push_back(n);
  }
  const size_t m = instance.normals.size();
  if (doc.contains("weights") && !doc["weights"].is_null()) {
    const json& w = doc["weights"];
    if (!w.is_array()) return absl::InvalidArgumentError("weights: not an array");
    if (w.size() != m) {
      return absl::InvalidArgumentError(
          absl::StrCat("weights: length ", w.size(), " differs from normals length ", m));
    }
    for (size_t i = 0; i < m; ++i) {
      if (!w[i].is_number()) return absl::InvalidArgumentError(absl::StrCat("weights[", i, "]: not a number"));
      instance.weights.push_back(w[i].get<double>());
    }
  }
  if (doc.contains("duals") && !doc["duals"].is_null()) {
    const json& d = doc["duals"];
    if (!d.is_array()) return absl::InvalidArgumentError("duals: not an array");
    if (d.size() != m) {
      return absl::InvalidArgumentError(
          absl::StrCat("duals: length ", d.size(), " differs from normals length ", m));
    }
    for (size_t i = 0; i < m; ++i) {
      if (d[i].is_null()) {
        instance.duals.push_back(SphericalPolygon::Hemisphere(instance.normals[i]));
        continue;
      }
      if (!d[i].is_array()) {
        return absl::InvalidArgumentError(absl::StrCat("duals[", i, "]: expected null or an array"));
      }
      std::vector<Vec3> hs;
      for (size_t k = 0; k < d[i].size(); ++k) {
        auto h = ReadVec3(d[i][k], absl::StrCat("duals[", i, "][", k, "]"));
        if (!h.ok()) return h.status();
        hs.push_back(*h);
      }
      instance.duals.push_back(SphericalPolygon::FromHalfspaces(std::move(hs)));
    }
  }
  const absl::Status valid = ValidateMhpInstance(instance);
  if (!valid.ok()) return valid;
  return instance;
}

json ToJsonVec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

json SolutionJson(const MhpSolution& s) {
  json out;
  out["feasible"] = s.feasible;
  if (s.feasible) {
    out["objective"] = s.objective;
  } else {
    out["reason"] = s.reason;
  }
  out["setups"] = json::array();
  if (s.feasible) {
    for (const MhpSide& side : s.sides) {
      out["setups"].push_back({{"direction", ToJsonVec(side.direction)}, {"members", side.members}});
    }
  }
  const MhpStats& st = s.stats;
  out["stats"] = {{"input_normals", st.input_normals},   {"unique_normals", st.unique_normals},
                  {"circles", st.circles},               {"degenerate_circles", st.degenerate_circles},
                  {"truncated_circles", st.truncated_circles}, {"assignments", st.assignments},
                  {"evaluated", st.evaluated},           {"pruned", st.pruned}};
  return out;
}

}  // namespace

int RunMhp(const CommandArgs& argv) {
  auto args = Args::Parse(argv, {{"algorithm"}, {"json"}});
  if (!args.ok()) return ReportError("mhp", args.status());
  if (args->positional().size() != 1) {
    return ReportError("mhp", absl::InvalidArgumentError("expected exactly one INSTANCE.json"));
  }
  const std::string algorithm = args->Get("algorithm", "sweep");
  if (algorithm != "sweep" && algorithm != "brute") {
    return ReportError("mhp", absl::InvalidArgumentError(
                                  "--algorithm: expected sweep or brute, got '" + algorithm + "'"));
  }
  const std::string& path = args->positional()[0];
  std::ifstream file(path, std::ios::binary);
  if (!file) return ReportError("mhp", absl::NotFoundError(path + ": cannot open"));
  std::stringstream buffer;
  buffer << file.rdbuf();
  auto instance = ParseInstance(buffer.str(), path);
  if (!instance.ok()) return ReportError("mhp", instance.status());
  auto solution = algorithm == "sweep" ? SolveMhpSweep(*instance) : SolveMhpBruteForce(*instance);
  if (!solution.ok()) return ReportError("mhp", solution.status());
  if (args->Has("json")) {
    std::printf("%s\n", SolutionJson(*solution).dump().c_str());
    return 0;
  }
  const MhpSolution& s = *solution;
  std::printf("%s: %zu normals (%lld distinct), algorithm %s\n", path.c_str(),
              instance->normals.size(), static_cast<long long>(s.stats.unique_normals),
              algorithm.c_str());
  if (!s.feasible) {
    std::printf("  infeasible: %s\n", s.reason.c_str());
    return 0;
  }
  std::printf("  objective E = %.12g\n", s.objective);
  for (int k = 0; k < 2; ++k) {
    const MhpSide& side = s.sides[k];
    std::printf("  setup %d: direction [%.9f, %.9f, %.9f], %zu normals\n", k + 1, side.direction.x,
                side.direction.y, side.direction.z, side.members.size());
  }
  std::printf("  circles %lld (degenerate %lld, truncated %lld), splits evaluated %lld, pruned %lld\n",
              static_cast<long long>(s.stats.circles), static_cast<long long>(s.stats.degenerate_circles),
              static_cast<long long>(s.stats.truncated_circles), static_cast<long long>(s.stats.evaluated),
              static_cast<long long>(s.stats.pruned));
  return 0;
}

}  // namespace sp::cli
