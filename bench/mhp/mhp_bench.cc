// Sweep vs brute-force reference on the same random instances (fixed seed), hemisphere duals
// and random convex duals, and the sweep on the planner's real instances for
// examples/block_featuretype.stl (bench/mhp/data, dumped once from the MHP calls of
// SolveTwoSetups: the visibility duals, a bisection step with mixed duals, and the
// all-hemisphere fallback), and single circles carrying 40..100 general-dual normals (the
// exact on-circle branch and bound). Run:
//   build/bench/mhp/mhp_bench --benchmark_min_time=0.01
// Complexity fits (BigO) are printed per family; see docs/PERFORMANCE.md, "MHP sweep". The brute
// force at m = 500 and 1000 runs once (about a minute at m = 1000). Every sweep row runs the
// default, parallel sweep (SerialSweep/*: MhpOptions::parallel = false) and reports wall time
// ("Time") and the CPU time of all the process's threads ("CPU").
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>

#include "benchmark/benchmark.h"
#include "core/common/angles.h"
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

// The random families of the scaling table (docs/PERFORMANCE.md, "MHP sweep"):
//   kHemisphere: every dual the normal's own hemisphere;
//   kTable: the hemisphere clipped by one obstacle shared by every normal (the machine table: no
//     tool direction below z = 0), a lune, so every dual is a general polygon while large
//     instances stay feasible;
//   kPentagon: a random 5-gon around n, narrower than its hemisphere, so large instances are
//     infeasible and the brute force's intersections empty early.
enum class Duals { kHemisphere, kTable, kPentagon };

MhpInstance MakeInstance(int m, Duals duals) {
  std::mt19937_64 rng((duals == Duals::kTable ? 777 : 4242) + m);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  MhpInstance in;
  for (int i = 0; i < m; ++i) {
    const Vec3 n = RandomUnit(rng);
    in.normals.push_back(n);
    in.weights.push_back(0.5 + uni(rng));
    if (duals == Duals::kTable) {
      in.duals.push_back(SphericalPolygon::FromHalfspaces({n, Vec3{0, 0, 1}}));
    } else if (duals == Duals::kPentagon) {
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
  auto vec = [](const nlohmann::json& v) { return Vec3{v[0].get<double>(), v[1].get<double>(), v[2].get<double>()}; };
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
  bool proven = false;
  for (auto _ : state) {
    auto s = SolveMhpSweep(in);
    if (!s.ok()) {
      state.SkipWithError(std::string(s.status().message()).c_str());
      return;
    }
    objective = s->feasible ? s->objective : -1.0;
    proven = s->proven_optimal;
  }
  state.counters["E"] = objective;  // -1: infeasible
  state.counters["proven"] = proven ? 1.0 : 0.0;
  state.counters["m"] = static_cast<double>(in.normals.size());
}
BENCHMARK_CAPTURE(BM_Planner, block_visibility_duals, "block_featuretype_visibility_duals.json", false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_Planner, block_mixed_duals, "block_featuretype_mixed_duals.json", false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_Planner, block_hemisphere_duals, "block_featuretype_mixed_duals.json", true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

enum class Solver { kSweep, kSerialSweep, kBrute };

void BM_Mhp(benchmark::State& state, Duals duals, Solver solver) {
  const MhpInstance in = MakeInstance(static_cast<int>(state.range(0)), duals);
  MhpOptions options;
  options.parallel = solver == Solver::kSweep;
  MhpSolution last;
  for (auto _ : state) {
    auto s = solver == Solver::kBrute ? SolveMhpBruteForce(in) : SolveMhpSweep(in, StopToken{}, options);
    if (!s.ok()) {
      state.SkipWithError(std::string(s.status().message()).c_str());
      return;
    }
    last = *std::move(s);
  }
  state.counters["E"] = last.objective;
  state.counters["circles"] = static_cast<double>(last.stats.circles);
  state.counters["evaluated"] = static_cast<double>(last.stats.evaluated);
  state.SetComplexityN(state.range(0));
}

// Per dual family: Sweep/<family> (the default, parallel sweep) and SerialSweep/<family>
// (MhpOptions::parallel = false) over m = 50..2000, Brute/<family> over m = 50..200 and
// Brute/<family>/once at m = 500 and 1000 (one iteration: tens of seconds each). The sweeps
// report wall time ("Time") and the CPU time of every thread of the process ("CPU").
const bool kMhpFamiliesRegistered = [] {
  for (const auto& [family, duals] : {std::pair{"hemisphere", Duals::kHemisphere},
                                      std::pair{"convex", Duals::kPentagon}, std::pair{"table", Duals::kTable}}) {
    const std::string name(family);
    for (const auto& [prefix, solver] :
         {std::pair{"Sweep/", Solver::kSweep}, std::pair{"SerialSweep/", Solver::kSerialSweep}}) {
      benchmark::RegisterBenchmark((prefix + name).c_str(), BM_Mhp, duals, solver)
          ->Arg(50)
          ->Arg(100)
          ->Arg(200)
          ->Arg(500)
          ->Arg(1000)
          ->Arg(2000)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MeasureProcessCPUTime()
          ->Complexity();
    }
    benchmark::RegisterBenchmark(("Brute/" + name).c_str(), BM_Mhp, duals, Solver::kBrute)
        ->Arg(50)
        ->Arg(100)
        ->Arg(200)
        ->Unit(benchmark::kMillisecond)
        ->Complexity();
    benchmark::RegisterBenchmark(("Brute/" + name + "/once").c_str(), BM_Mhp, duals, Solver::kBrute)
        ->Arg(500)
        ->Arg(1000)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

// One great circle (z = 0) carrying k normals whose duals are general polygons, the case the
// on-circle branch and bound exists for (the brute force refuses k > 20):
//   lunes:    H(n) ∩ H(g) with g in the plane at +-(0.3..1.3) rad from n (tests/mhp's planar
//             reference family); nothing is ever forced;
//   wide:     H(n) cut by one or two planes tilted at random by up to ~0.3 rad (3D), plus 4
//             random off-circle normals;
//   labelled: square caps around +z or -z, labels interleaved (the one feasible split is far
//             from separable; propagation finds it);
//   prism:    a k-facet prism with two caps of weight k / 4 (hemisphere duals) and facet duals
//             H(n) ∩ H(rot(n, +0.4)) ∩ H(rot(n, -0.4)) (a star-like non-convex side wall).
enum class CircleKind { kLunes, kWide, kLabelled, kPrism };

MhpInstance MakeCircle(CircleKind kind, int k) {
  std::mt19937_64 rng(9000 + k + 1000 * static_cast<int>(kind));
  std::uniform_real_distribution<double> uni(0.0, 2 * kPi), wd(0.2, 2.0), bd(0.3, 1.3);
  auto in_plane = [](double a) { return Vec3{std::cos(a), std::sin(a), 0.0}; };
  MhpInstance in;
  for (int u = 0; u < k; ++u) {
    const double a = kind == CircleKind::kPrism ? 2 * kPi * u / k + 0.1 : uni(rng);
    const Vec3 n = in_plane(a);
    in.normals.push_back(n);
    in.weights.push_back(kind == CircleKind::kPrism ? 1.0 : wd(rng));
    std::vector<Vec3> hs = {n};
    switch (kind) {
      case CircleKind::kLunes:
        hs.push_back(in_plane(a + (rng() % 2 ? bd(rng) : -bd(rng))));
        break;
      case CircleKind::kWide:
        hs.push_back(Normalized(n + RandomUnit(rng) * 0.3));
        if (rng() % 2) hs.push_back(Normalized(n + RandomUnit(rng) * 0.3));
        break;
      case CircleKind::kLabelled: {
        const Vec3 c{0, 0, u % 2 == 0 ? 1.0 : -1.0};
        const Vec3 e1 = AnyOrthogonal(c), e2 = Cross(c, e1);
        hs.clear();
        for (int q = 0; q < 4; ++q) {
          hs.push_back(c + (e1 * std::cos(q * kPi / 2) + e2 * std::sin(q * kPi / 2)) * -0.5);
        }
        break;
      }
      case CircleKind::kPrism:
        hs.push_back(in_plane(a + 0.4));
        hs.push_back(in_plane(a - 0.4));
        break;
    }
    in.duals.push_back(SphericalPolygon::FromHalfspaces(hs));
  }
  if (kind == CircleKind::kLabelled) {  // interleave the labels in index and angle order
    std::shuffle(in.duals.begin(), in.duals.end(), rng);
  }
  if (kind == CircleKind::kWide || kind == CircleKind::kPrism) {
    const int extra = kind == CircleKind::kWide ? 4 : 2;
    for (int e = 0; e < extra; ++e) {
      const Vec3 n = kind == CircleKind::kWide ? RandomUnit(rng) : Vec3{0, 0, e == 0 ? 1.0 : -1.0};
      in.normals.push_back(n);
      in.weights.push_back(kind == CircleKind::kWide ? wd(rng) : k / 4.0);
      in.duals.push_back(SphericalPolygon::Hemisphere(n));
    }
  }
  return in;
}

void BM_Circle(benchmark::State& state, CircleKind kind) {
  const MhpInstance in = MakeCircle(kind, static_cast<int>(state.range(0)));
  MhpSolution last;
  for (auto _ : state) {
    auto s = SolveMhpSweep(in);
    if (!s.ok()) {
      state.SkipWithError(std::string(s.status().message()).c_str());
      return;
    }
    last = *std::move(s);
  }
  state.counters["E"] = last.feasible ? last.objective : -1.0;
  state.counters["nodes"] = static_cast<double>(last.stats.branch_nodes);
  state.counters["proven"] = last.proven_optimal ? 1.0 : 0.0;
}
BENCHMARK_CAPTURE(BM_Circle, lunes, CircleKind::kLunes)
    ->Arg(30)
    ->Arg(60)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_Circle, wide, CircleKind::kWide)
    ->Arg(30)
    ->Arg(60)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_Circle, labelled, CircleKind::kLabelled)
    ->Arg(60)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_Circle, prism, CircleKind::kPrism)
    ->Arg(40)
    ->Arg(60)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace sp

BENCHMARK_MAIN();
