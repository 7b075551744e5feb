// CPU time of the visibility maps (docs/PERFORMANCE.md, "100k plan"): the same 256-direction
// maps of `samples` area-weighted samples computed sample by sample (ComputeVisibilityMap, each
// sample's rays one stream) and by ComputeVisibilityMaps (blocks of neighbouring samples, the
// rays of one direction one stream), both on one thread, alternating; then the cones. Prints
// thread CPU seconds and checks that both give the same maps.
//   map_blocks_cpu PART [--tool-radius R] [--samples S] [--repeat N]
#include <tbb/task_arena.h>

#include <cstdio>
#include <vector>

#include "bench/visibility/bench_part.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/visibility_cone.h"
#include "core/visibility/visibility_map.h"

int main(int argc, char** argv) {
  using namespace sp;
  using bench::ThreadCpuSeconds;
  bench::PartArgs args;
  if (!bench::ParsePartArgs(argc, argv, "[--tool-radius R] [--samples S] [--repeat N]", &args)) return 2;
  const std::unique_ptr<bench::MapSetup> setup = bench::SetUpMaps(args);
  if (setup == nullptr) return 1;
  const std::unique_ptr<AccessibilityOracle>& oracle = setup->oracle;
  const SurfaceSamples& samples = setup->samples;
  const DirectionSet& directions = setup->directions;
  const VisibilityMapOptions& options = setup->options;
  tbb::task_arena one_thread(1);
  for (int rep = 0; rep < args.repeat; ++rep) {
    const double t0 = ThreadCpuSeconds();
    std::vector<VisibilityMap> alone(samples.points.size());
    for (size_t s = 0; s < alone.size(); ++s) {
      alone[s] = ComputeVisibilityMap(*oracle, samples.points[s], samples.normals[s], directions, options);
    }
    const double t1 = ThreadCpuSeconds();
    std::vector<VisibilityMap> blocks;
    one_thread.execute([&] { blocks = *ComputeVisibilityMaps(*oracle, samples, directions, options); });
    const double t2 = ThreadCpuSeconds();
    std::vector<VisibilityCone> cones;
    one_thread.execute([&] { cones = *FitVisibilityCones(blocks, samples, directions); });
    const double t3 = ThreadCpuSeconds();
    int64_t differ = 0;
    for (size_t s = 0; s < alone.size(); ++s) differ += alone[s].bits != blocks[s].bits;
    std::printf("maps sample by sample %.3f s, in blocks %.3f s (%lld maps differ); cones %.3f s\n", t1 - t0, t2 - t1,
                static_cast<long long>(differ), t3 - t2);
  }
  return 0;
}
