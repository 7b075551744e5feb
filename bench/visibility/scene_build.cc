// Wall and CPU time of AccessibilityOracle::Build alone, the plan's `scene` stage (docs/PERFORMANCE.md,
// "A million faces"), and a checksum of the built scene's counts so that two builds can be compared.
// CPU time is the process's user + system time (getrusage), which covers every oneTBB and Embree
// thread; `--threads N` caps oneTBB (and so Embree's builds) with tbb::global_control.
//   scene_build PART [--tool-radius R] [--repeat N] [--threads N]
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "bench/visibility/bench_part.h"
#include "core/visibility/accessibility_oracle.h"

int main(int argc, char** argv) {
  using namespace sp;
  bench::PartArgs args;
  if (!bench::ParsePartArgs(argc, argv, "[--tool-radius R] [--repeat N] [--threads N]", &args)) return 2;
  std::unique_ptr<tbb::global_control> limit;
  if (args.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);
  }
  auto loaded = bench::LoadPart(args.part);
  if (!loaded) return 1;
  for (int rep = 0; rep < args.repeat; ++rep) {
    const double cpu0 = bench::ProcessCpuSeconds();
    const auto wall0 = std::chrono::steady_clock::now();
    auto oracle = AccessibilityOracle::Build(loaded->mesh, ToolSpec{args.tool_radius, 0, 0});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu = bench::ProcessCpuSeconds() - cpu0;
    if (!oracle.ok()) {
      std::fprintf(stderr, "%s\n", std::string(oracle.status().message()).c_str());
      return 1;
    }
    const AccessSceneStats& s = (*oracle)->stats();
    std::printf(
        "build %d: wall %.3f s, cpu %.3f s; triangles %lld, capsules %lld, spheres %lld, strips %lld, "
        "patches %lld\n",
        rep, wall, cpu, static_cast<long long>(s.triangles), static_cast<long long>(s.capsules),
        static_cast<long long>(s.spheres), static_cast<long long>(s.strips), static_cast<long long>(s.patches));
    std::fflush(stdout);
  }
  return 0;
}
