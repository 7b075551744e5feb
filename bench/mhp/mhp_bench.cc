// Sweep vs brute-force reference on the same random instances (fixed seed), hemisphere duals
// and random convex duals. Run:
//   build/bench/mhp/mhp_bench --benchmark_min_time=0.01
// Complexity fits (BigO) are printed per family; see docs/PERFORMANCE.md, "MHP sweep".
#include <random>

#include "benchmark/benchmark.h"
#include "core/mhp/mhp.h"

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
