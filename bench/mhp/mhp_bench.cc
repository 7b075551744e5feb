// Sweep vs brute-force reference on the same random instances (fixed seed), hemisphere duals
// and random convex duals, and the sweep on the planner's real instances for
// examples/block_featuretype.stl (bench/mhp/data, dumped once from the MHP calls of
// SolveTwoSetups: the visibility duals, a bisection step with mixed duals, and the
// all-hemisphere fallback). Run:
//   build/bench/mhp/mhp_bench --benchmark_min_time=0.01
// Complexity fits (BigO) are printed per family; see docs/PERFORMANCE.md, "MHP sweep".
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "benchmark/benchmark.h"
#include "core/mhp/mhp.h"
#include "nlohmann/json.hpp"

namespace sp {
namespace {

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (;;) {
    const Vec3 v{g(rng), g(rng), g(rng)};
    if (Norm(v) > 1e-3) return Normalized(v);
  }
}

MhpInstance MakeInstance(int m, bool convex_duals) {
  std::mt19937_64 rng(4242 + m);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  MhpInstance in;
  for (int i = 0; i < m; ++i) {
    const Vec3 n = RandomUnit(rng);
    in.normals.push_back(n);
    in.weights.push_back(0.5 + uni(rng));
    if (convex_duals) {
      // A wide 5-gon around n (visibility-cone-like): duals rarely empty.
      std::vector<Vec3> hs;
      for (int k = 0; k < 5; ++k) hs.push_back(Normalized(n * 0.8 + RandomUnit(rng) * 0.6));
      in.duals.push_back(SphericalPolygon::FromHalfspaces(hs));
    }
  }
  return in;
}

// The dumped planner instance, read as it was (no re-normalisation, so it is bit-identical to
// what SolveMhpSweep received). `hemisphere`: drop the duals (the planner's fallback call).
MhpInstance LoadPlannerInstance(const std::string& name, bool hemisphere) {
  std::ifstream file(std::string(SP_BENCH_DATA_DIR) + "/" + name);
  std::stringstream text;
  text << file.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(text.str(), nullptr, false);
  MhpInstance in;
  if (doc.is_discarded()) return in;
  auto vec = [](const nlohmann::json& v) {
    return Vec3{v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  };
  for (const auto& n : doc["normals"]) in.normals.push_back(vec(n));
  for (const auto& w : doc["weights"]) in.weights.push_back(w.get<double>());
  if (!hemisphere) {
    for (const auto& d : doc["duals"]) {
      std::vector<Vec3> hs;
      for (const auto& h : d) hs.push_back(vec(h));
      in.duals.push_back(SphericalPolygon::FromHalfspaces(hs));
    }
  }
  return in;
}

void BM_Planner(benchmark::State& state, const char* name, bool hemisphere) {
  const MhpInstance in = LoadPlannerInstance(name, hemisphere);
  if (in.normals.empty()) {
    state.SkipWithError("cannot read the instance");
    return;
  }
  double objective = 0.0;
  for (auto _ : state) {
    auto s = SolveMhpSweep(in);
    if (!s.ok()) {
      state.SkipWithError(std::string(s.status().message()).c_str());
      return;
    }
    objective = s->feasible ? s->objective : -1.0;
  }
  state.counters["E"] = objective;  // -1: infeasible
  state.counters["m"] = static_cast<double>(in.normals.size());
}
BENCHMARK_CAPTURE(BM_Planner, block_visibility_duals, "block_featuretype_visibility_duals.json",
                  false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Planner, block_mixed_duals, "block_featuretype_mixed_duals.json", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Planner, block_hemisphere_duals, "block_featuretype_mixed_duals.json", true)
    ->Unit(benchmark::kMillisecond);

template <bool kConvex, bool kBrute>
void BM_Mhp(benchmark::State& state) {
  const MhpInstance in = MakeInstance(static_cast<int>(state.range(0)), kConvex);
  double objective = 0.0;
  for (auto _ : state) {
    auto s = kBrute ? SolveMhpBruteForce(in) : SolveMhpSweep(in);
    if (!s.ok()) {
      state.SkipWithError(std::string(s.status().message()).c_str());
      return;
    }
    objective = s->objective;
  }
  state.counters["E"] = objective;
  state.SetComplexityN(state.range(0));
}

BENCHMARK_TEMPLATE(BM_Mhp, false, false)
    ->Name("Sweep/hemisphere")->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Arg(1000)->Arg(2000)
    ->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK_TEMPLATE(BM_Mhp, false, true)
    ->Name("Brute/hemisphere")->Arg(50)->Arg(100)->Arg(200)
    ->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK_TEMPLATE(BM_Mhp, true, false)
    ->Name("Sweep/convex")->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Arg(1000)->Arg(2000)
    ->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK_TEMPLATE(BM_Mhp, true, true)
    ->Name("Brute/convex")->Arg(50)->Arg(100)->Arg(200)
    ->Unit(benchmark::kMillisecond)->Complexity();

}  // namespace
}  // namespace sp

BENCHMARK_MAIN();
