// CPU time of the visibility maps (docs/PERFORMANCE.md, "100k plan"): the same 256-direction
// maps of `samples` area-weighted samples computed sample by sample (ComputeVisibilityMap, each
// sample's rays one stream) and by ComputeVisibilityMaps (blocks of neighbouring samples, the
// rays of one direction one stream), both on one thread, alternating; then the cones. Prints
// thread CPU seconds and checks that both give the same maps.
//   map_blocks_cpu PART [--tool-radius R] [--samples S] [--repeat N]
#include <tbb/task_arena.h>
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/mesh/load_mesh.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/visibility_cone.h"
#include "core/visibility/visibility_map.h"

namespace {

double ThreadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sp;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PART [--tool-radius R] [--samples S] [--repeat N]\n", argv[0]);
    return 2;
  }
  double radius = 1.0;
  int samples_wanted = 20000, repeat = 3;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--tool-radius")) radius = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--samples")) samples_wanted = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
  }
  auto loaded = LoadMeshFile(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", std::string(loaded.status().message()).c_str());
    return 1;
  }
  const TriangleMesh& mesh = loaded->mesh;
  auto oracle = AccessibilityOracle::Build(mesh, ToolSpec{radius, 0, 0});
  if (!oracle.ok()) {
    std::fprintf(stderr, "%s\n", std::string(oracle.status().message()).c_str());
    return 1;
  }
  SamplingOptions sampling;
  sampling.seed = 1;
  sampling.samples = samples_wanted;
  const SurfaceSamples samples = *SampleSurface(mesh, std::vector<bool>(mesh.faces.size(), true), sampling, {});
  const DirectionSet directions(256, 6);
  VisibilityMapOptions options;
  options.directions = 256;
  tbb::task_arena one_thread(1);
  for (int rep = 0; rep < repeat; ++rep) {
    const double t0 = ThreadCpuSeconds();
    std::vector<VisibilityMap> alone(samples.points.size());
    for (size_t s = 0; s < alone.size(); ++s) {
      alone[s] = ComputeVisibilityMap(**oracle, samples.points[s], samples.normals[s], directions, options);
    }
    const double t1 = ThreadCpuSeconds();
    std::vector<VisibilityMap> blocks;
    one_thread.execute([&] { blocks = *ComputeVisibilityMaps(**oracle, samples, directions, options); });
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
