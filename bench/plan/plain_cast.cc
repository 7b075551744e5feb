// The baseline of the 1M-face comparison (docs/PERFORMANCE.md: the whole plan against a plain 256-ray cast):
// loads the part as `setup-planner plan` does, builds a plain Embree scene of its triangles and
// casts D rays (the Fibonacci directions of the visibility map, core/sampling) from every face
// centroid, any-hit, on every core. What a naive visibility computation of every face costs, with
// no configuration space, no inflated part and no sampling.
//   plain_cast PART [--directions D] [--weld-tolerance T]
// Prints the load, build and cast times and the blocked-ray count; bench/plan/plan_vs_plain_cast.sh
// runs it side by side with the plan.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/common/bounding_box.h"
#include "core/common/parallel_for.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/sampling/sphere_directions.h"
#include "core/visibility/ray_caster.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PART [--directions D] [--weld-tolerance T]\n", argv[0]);
    return 2;
  }
  int directions = 256;
  sp::LoadOptions load;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--directions") {
      directions = std::atoi(argv[i + 1]);
    } else if (flag == "--weld-tolerance") {
      load.weld.relative_tolerance = std::atof(argv[i + 1]);
    } else {
      std::fprintf(stderr, "%s: unknown option %s\n", argv[0], flag.c_str());
      return 2;
    }
  }
  if (directions < 1) {
    std::fprintf(stderr, "%s: --directions must be at least 1\n", argv[0]);
    return 2;
  }
  const Clock::time_point t0 = Clock::now();
  auto loaded = sp::LoadMeshFile(argv[1], load);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", std::string(loaded.status().message()).c_str());
    return 1;
  }
  const sp::TriangleMesh& mesh = loaded->mesh;
  const Clock::time_point t1 = Clock::now();
  auto caster = sp::RayCaster::Build(mesh);
  if (!caster.ok()) {
    std::fprintf(stderr, "%s\n", std::string(caster.status().message()).c_str());
    return 1;
  }
  const Clock::time_point t2 = Clock::now();
  const std::vector<sp::Vec3> dirs = sp::SphereDirections(directions);
  // Rays start a hair off the face (1e-6 of the part's size) so the face itself is not hit.
  const double eps = 1e-6 * sp::BoundingBoxOf(mesh.vertices).Diagonal();
  std::atomic<long long> blocked{0};
  const absl::Status status =
      sp::ParallelForChunks(mesh.faces.size(), 256, sp::StopToken(), [&](size_t begin, size_t end) {
        long long local = 0;
        for (size_t f = begin; f < end; ++f) {
          const auto& face = mesh.faces[f];
          const sp::Vec3 a = mesh.vertices[face[0]], b = mesh.vertices[face[1]], c = mesh.vertices[face[2]];
          const sp::Vec3 n = sp::Cross(b - a, c - a);
          const double len = sp::Norm(n);
          const sp::Vec3 origin = (a + b + c) / 3.0 + (len > 0 ? n * (eps / len) : sp::Vec3{});
          for (const sp::Vec3& d : dirs) local += caster.value()->Occluded(origin, d, 0.0) ? 1 : 0;
        }
        blocked.fetch_add(local, std::memory_order_relaxed);
      });
  const Clock::time_point t3 = Clock::now();
  if (!status.ok()) return 1;
  const double rays = static_cast<double>(mesh.faces.size()) * directions;
  std::printf(
      "%s: %zu faces, %d directions: load %.3f s, build %.3f s, cast %.3f s (%.1f M rays/s), total %.3f s; "
      "%lld of %.0f rays blocked\n",
      argv[1], mesh.faces.size(), directions, Seconds(t1 - t0), Seconds(t2 - t1), Seconds(t3 - t2),
      rays / Seconds(t3 - t2) / 1e6, Seconds(t3 - t0), blocked.load(), rays);
  return 0;
}
