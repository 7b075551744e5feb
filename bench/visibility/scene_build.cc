// Wall and CPU time of AccessibilityOracle::Build alone, the plan's `scene` stage (docs/PERFORMANCE.md,
// "Scene build"), and a checksum of the built scene's counts so that two builds can be compared.
// CPU time is the process's user + system time (getrusage), which covers every oneTBB and Embree
// thread; `--threads N` caps oneTBB (and so Embree's builds) with tbb::global_control.
//   scene_build PART [--tool-radius R] [--repeat N] [--threads N]
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "core/mesh/load_mesh.h"
#include "core/visibility/accessibility_oracle.h"

namespace {

double ProcessCpuSeconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sp;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PART [--tool-radius R] [--repeat N] [--threads N]\n", argv[0]);
    return 2;
  }
  double radius = 1.0;
  int repeat = 3, threads = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--tool-radius")) radius = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  auto loaded = LoadMeshFile(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", std::string(loaded.status().message()).c_str());
    return 1;
  }
  for (int rep = 0; rep < repeat; ++rep) {
    const double cpu0 = ProcessCpuSeconds();
    const auto wall0 = std::chrono::steady_clock::now();
    auto oracle = AccessibilityOracle::Build(loaded->mesh, ToolSpec{radius, 0, 0});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu = ProcessCpuSeconds() - cpu0;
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
