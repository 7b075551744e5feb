// What the one-part drivers of bench/visibility share: their command line
// (PART [--tool-radius R] [--samples S] [--repeat N] [--threads N]), the part loaded (with its
// oracle and samples for the map drivers), and the CPU clocks they report (a thread's, for
// single-thread work on a loaded machine; the process's, for work spread over oneTBB's and
// Embree's threads).
#ifndef SETUP_PLANNER_BENCH_VISIBILITY_BENCH_PART_H_
#define SETUP_PLANNER_BENCH_VISIBILITY_BENCH_PART_H_

#include <sys/resource.h>
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/mesh/load_mesh.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/visibility_map.h"

namespace sp::bench {

struct PartArgs {
  const char* part = nullptr;
  double tool_radius = 1.0;
  int samples = 20000;
  int repeat = 3;
  int threads = 0;  // 0: oneTBB's default
};

// Fills `args` (whose fields hold the defaults) from argv; prints the usage line with
// `options` (the flags the driver reads) and returns false when PART is missing.
inline bool ParsePartArgs(int argc, char** argv, const char* options, PartArgs* args) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PART %s\n", argv[0], options);
    return false;
  }
  args->part = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--tool-radius")) args->tool_radius = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--samples")) args->samples = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeat")) args->repeat = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) args->threads = std::atoi(argv[i + 1]);
  }
  return true;
}

// The loaded part, or nothing after printing why not.
inline std::optional<LoadedMesh> LoadPart(const char* path) {
  auto loaded = LoadMeshFile(path);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", std::string(loaded.status().message()).c_str());
    return std::nullopt;
  }
  return *std::move(loaded);
}

// The oracle of a ball of `radius` (no length, no holder), or null after printing why not.
inline std::unique_ptr<AccessibilityOracle> BuildOracle(const TriangleMesh& mesh, double radius) {
  auto oracle = AccessibilityOracle::Build(mesh, ToolSpec{radius, 0, 0});
  if (!oracle.ok()) {
    std::fprintf(stderr, "%s\n", std::string(oracle.status().message()).c_str());
    return nullptr;
  }
  return *std::move(oracle);
}

// `count` area-weighted samples over every face, seed 1 (the plan's default seed).
inline SurfaceSamples AreaSamples(const TriangleMesh& mesh, int count) {
  SamplingOptions sampling;
  sampling.seed = 1;
  sampling.samples = count;
  return *SampleSurface(mesh, std::vector<bool>(mesh.faces.size(), true), sampling, {});
}

// What the map drivers time: the part, its oracle, `args.samples` area-weighted samples, and the
// plan's 256 directions with the maps' options for them.
struct MapSetup {
  LoadedMesh loaded;
  std::unique_ptr<AccessibilityOracle> oracle;
  SurfaceSamples samples;
  DirectionSet directions{256, 6};
  VisibilityMapOptions options;
};

// The set-up for `args`, or null after printing why not.
inline std::unique_ptr<MapSetup> SetUpMaps(const PartArgs& args) {
  auto setup = std::make_unique<MapSetup>();
  std::optional<LoadedMesh> loaded = LoadPart(args.part);
  if (!loaded) return nullptr;
  setup->loaded = *std::move(loaded);
  setup->oracle = BuildOracle(setup->loaded.mesh, args.tool_radius);
  if (setup->oracle == nullptr) return nullptr;
  setup->samples = AreaSamples(setup->loaded.mesh, args.samples);
  setup->options.directions = setup->directions.size();
  return setup;
}

inline double ThreadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// User + system time of every thread of the process.
inline double ProcessCpuSeconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace sp::bench

#endif  // SETUP_PLANNER_BENCH_VISIBILITY_BENCH_PART_H_
