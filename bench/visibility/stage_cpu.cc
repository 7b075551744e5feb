// CPU time of the visibility stage's pieces on one thread (docs/PERFORMANCE.md, "100k plan"
// and "A million faces"): the maps and cones of `samples` area-weighted samples over 256
// directions (the plan's defaults), then the assign stage's per-face work, the start check and
// the exact rows of two directions at every face centroid. Thread CPU time, so that runs on a
// loaded machine stay comparable; side by side with another build, compile the same file there.
//   stage_cpu PART [--tool-radius R] [--samples S] [--repeat N]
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
  args.repeat = 2;
  if (!bench::ParsePartArgs(argc, argv, "[--tool-radius R] [--samples S] [--repeat N]", &args)) return 2;
  const std::unique_ptr<bench::MapSetup> setup = bench::SetUpMaps(args);
  if (setup == nullptr) return 1;
  const TriangleMesh& mesh = setup->loaded.mesh;
  const std::unique_ptr<AccessibilityOracle>& oracle = setup->oracle;
  const SurfaceSamples& samples = setup->samples;
  const DirectionSet& directions = setup->directions;
  const VisibilityMapOptions& map_options = setup->options;
  // Two setup directions of the 1M block's plan.
  const Vec3 setups[2] = {{0.15575687826541867, 0.15458775183511944, 0.9756241191440356},
                          {-0.1574596553455128, -0.15425404346958627, -0.9754035816069958}};
  for (int rep = 0; rep < args.repeat; ++rep) {
    const double t0 = ThreadCpuSeconds();
    std::vector<VisibilityMap> maps(samples.points.size());
    for (size_t s = 0; s < maps.size(); ++s) {
      maps[s] = ComputeVisibilityMap(*oracle, samples.points[s], samples.normals[s], directions, map_options);
    }
    const double t1 = ThreadCpuSeconds();
    int64_t cuts = 0;
    for (size_t s = 0; s < maps.size(); ++s) cuts += FitVisibilityCone(maps[s], directions, samples.normals[s]).cuts;
    const double t2 = ThreadCpuSeconds();
    int64_t clear = 0, reached = 0;
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      const int32_t i = static_cast<int32_t>(f);
      clear += oracle->StartClear(FaceCentroid(mesh, i), FaceNormal(mesh, i));
    }
    const double t3 = ThreadCpuSeconds();
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      const int32_t i = static_cast<int32_t>(f);
      uint8_t out[2];
      oracle->AccessibleDirections(FaceCentroid(mesh, i), FaceNormal(mesh, i), setups, 2, out);
      reached += out[0] + out[1];
    }
    const double t4 = ThreadCpuSeconds();
    std::printf(
        "maps %.3f s, cones %.3f s (%lld cuts); faces: start checks %.3f s (%lld clear), rows of 2 directions %.3f s "
        "(%lld reached)\n",
        t1 - t0, t2 - t1, static_cast<long long>(cuts), t3 - t2, static_cast<long long>(clear), t4 - t3,
        static_cast<long long>(reached));
  }
  return 0;
}
