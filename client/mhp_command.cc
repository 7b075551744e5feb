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
#include "client/mhp_instance_json.h"
#include "core/mhp/mhp.h"
#include "nlohmann/json.hpp"

namespace sp::cli {
namespace {

using nlohmann::json;

json ToJsonVec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

json SolutionJson(const MhpSolution& s) {
  json out;
  out["feasible"] = s.feasible;
  out["proven_optimal"] = s.proven_optimal;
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
  out["stats"] = {{"input_normals", st.input_normals},
                  {"unique_normals", st.unique_normals},
                  {"circles", st.circles},
                  {"degenerate_circles", st.degenerate_circles},
                  {"truncated_circles", st.truncated_circles},
                  {"branch_nodes", st.branch_nodes},
                  {"assignments", st.assignments},
                  {"evaluated", st.evaluated},
                  {"pruned", st.pruned}};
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
    return ReportError("mhp",
                       absl::InvalidArgumentError("--algorithm: expected sweep or brute, got '" + algorithm + "'"));
  }
  const std::string& path = args->positional()[0];
  std::ifstream file(path, std::ios::binary);
  if (!file) return ReportError("mhp", absl::NotFoundError(path + ": cannot open"));
  std::stringstream buffer;
  buffer << file.rdbuf();
  auto instance = ParseMhpInstanceJson(buffer.str(), path);
  if (!instance.ok()) return ReportError("mhp", instance.status());
  auto solution = algorithm == "sweep" ? SolveMhpSweep(*instance) : SolveMhpBruteForce(*instance);
  if (!solution.ok()) return ReportError("mhp", solution.status());
  if (args->Has("json")) {
    std::printf("%s\n", SolutionJson(*solution).dump().c_str());
    return 0;
  }
  const MhpSolution& s = *solution;
  std::printf("%s: %zu normals (%lld distinct), algorithm %s\n", path.c_str(), instance->normals.size(),
              static_cast<long long>(s.stats.unique_normals), algorithm.c_str());
  if (!s.feasible) {
    std::printf("  infeasible: %s\n", s.reason.c_str());
    return 0;
  }
  std::printf("  objective E = %.12g\n", s.objective);
  for (int k = 0; k < 2; ++k) {
    const MhpSide& side = s.sides[k];
    std::printf("  setup %d: direction [%.9f, %.9f, %.9f], %zu normals\n", k + 1, side.direction.x, side.direction.y,
                side.direction.z, side.members.size());
  }
  std::printf("  circles %lld (degenerate %lld, truncated %lld), splits evaluated %lld, pruned %lld\n",
              static_cast<long long>(s.stats.circles), static_cast<long long>(s.stats.degenerate_circles),
              static_cast<long long>(s.stats.truncated_circles), static_cast<long long>(s.stats.evaluated),
              static_cast<long long>(s.stats.pruned));
  if (!s.proven_optimal) std::printf("  not proven optimal: the on-circle node budget ran out\n");
  return 0;
}

}  // namespace sp::cli
