// Rays per second of the configuration-space accessibility queries — the default oracle (culled
// inflated scene and the tangent-plane test), the culled scene alone, and the earlier all-capsule
// scene (AccessSceneOptions::full_capsules) — against a plain Embree rtcOccluded1 loop
// (RayCaster::Occluded) and CGAL's AABB tree over the same rays, two reference loops that show
// where the cost lies (the inflated part's offset faces alone; plain rays started as close to the
// surface as ours), and the whole visibility stage (oracle build, maps, cones) on a
// ~100k-face part. Single-threaded except the stage benchmark, which uses every core (oneTBB).
//   build/bench/visibility/visibility_bench --benchmark_min_time=0.3
// Workloads (first argument): 0 = examples/block_featuretype.stl (weld 1e-6, 3476 faces) with
// r = 0.0625; 1 = a 1M-face torus with r = 0.1 (about one edge length); 2 = the same torus with
// r = 1 (ten edge lengths); 3 and 4 = 1 and 2 with 256 directions instead of 32. Second
// argument of the casts: 0 default oracle, 1 culled scene without the tangent-plane test, 2 full
// capsules without it.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "core/mesh/load_mesh.h"
#include "core/mesh/part_generators.h"
#include "core/sampling/sphere_directions.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/ray_caster.h"
#include "core/visibility/support_plane.h"
#include "core/visibility/visibility_cone.h"
#include "core/visibility/visibility_map.h"

namespace sp {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

// Parts (mesh and radius): 0 = the block with a 1/8" ball (inches, 5 x 2.5 x 1.4); 1 and 2 = the
// 1M-face torus (R 20, r 8, edges about 0.1 long) with r = 0.1 and r = 1: with full capsules the
// cost of a configuration-space ray grows with (r / edge length)^2, the number of capsules
// overlapping its start. Workloads 0-2 cast 32 directions per sample on parts 0-2; workloads 3
// and 4 cast the visibility map's default D = 256 (128 per hemisphere) on parts 1 and 2: the
// per-sample costs (tangent-plane test, start check) weigh 8x less against the rays, as in the
// stage itself.
int PartOf(int which) { return which >= 3 ? which - 2 : which; }
double RadiusFor(int part) { return part == 0 ? 0.0625 : part == 1 ? 0.1 : 1.0; }
int DirectionsFor(int which) { return which >= 3 ? 256 : 32; }
constexpr int kMaxDirections = 256;
constexpr int kMaxSamples = 4000;

TriangleMesh LoadPart(int part) {
  if (part == 0) {
    LoadOptions options;
    options.weld.relative_tolerance = 1e-6;
    auto loaded = LoadMeshFile(std::string(SP_SOURCE_DIR) + "/examples/block_featuretype.stl", options);
    if (!loaded.ok()) {
      std::fprintf(stderr, "%s\n", std::string(loaded.status().message()).c_str());
      std::exit(1);
    }
    return loaded->mesh;
  }
  return Torus(20, 8, 1000, 500);  // 1,000,000 faces
}

std::unique_ptr<AccessibilityOracle> BuildOracle(const TriangleMesh& mesh, double radius,
                                                 const AccessSceneOptions& scene, double* seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  auto oracle = AccessibilityOracle::Build(mesh, ToolSpec{radius, 0, 0}, AccessTolerance{}, scene);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!oracle.ok()) {
    std::fprintf(stderr, "%s\n", std::string(oracle.status().message()).c_str());
    std::exit(1);
  }
  return std::move(*oracle);
}

// A part's mesh, its oracles and the reference casters, shared by the workloads on it.
struct Part {
  TriangleMesh mesh;
  // By the second argument of BM_ConfigSpaceCasts; [0] always, the others on demand.
  std::unique_ptr<AccessibilityOracle> oracles[3];
  double build_s[3] = {0, 0, 0};
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<RayCaster> offset_caster;  // the offset faces alone (built on demand)
  std::unique_ptr<AabbTree> aabb;            // built on demand
  Triangles triangles;
};

// Rays of the accessibility stage: from the ball centres of up to kMaxSamples face centroids
// (every k-th face) along the directions with d . n >= 0.
struct Workload {
  Part* part = nullptr;
  std::vector<Vec3> near_origins;  // p + 2 delta n, per ray
  std::vector<char> settled;       // per sample: under its own tangent plane
  std::vector<Vec3> points, normals, origins, directions;
  std::vector<int> first_ray;  // per sample, into origins/directions; plus an end entry
  int64_t start_blocked = 0;   // samples whose t = 0 ball overlaps the part (no rays cast)
  int64_t rays_cast = 0;       // rays of the other samples: what the inflated scene traces
};

AccessSceneOptions SceneFor(int scene) {
  AccessSceneOptions options;
  options.support_plane_culling = scene == 0;
  options.full_capsules = scene == 2;
  return options;
}

Part& GetPart(int index, bool need_aabb, int scene) {
  static std::map<int, std::unique_ptr<Part>> cache;
  auto& slot = cache[index];
  if (!slot) {
    slot = std::make_unique<Part>();
    slot->mesh = LoadPart(index);
    slot->caster = std::move(*RayCaster::Build(slot->mesh));
  }
  Part& part = *slot;
  for (const int k : {0, scene}) {
    if (!part.oracles[k]) {
      part.oracles[k] = BuildOracle(part.mesh, RadiusFor(index), SceneFor(k), &part.build_s[k]);
    }
  }
  if (need_aabb && !part.aabb) {
    for (size_t f = 0; f < part.mesh.faces.size(); ++f) {
      const auto& t = part.mesh.faces[f];
      if (SquaredNorm(FaceNormalScaled(part.mesh, f)) == 0) continue;
      auto P = [&](int k) {
        const Vec3& v = part.mesh.vertices[t[k]];
        return K::Point_3(v.x, v.y, v.z);
      };
      part.triangles.emplace_back(P(0), P(1), P(2));
    }
    part.aabb = std::make_unique<AabbTree>(part.triangles.begin(), part.triangles.end());
    part.aabb->build();
  }
  return part;
}

Workload& Get(int which, bool need_aabb, int scene = 0) {
  static std::map<int, std::unique_ptr<Workload>> cache;
  Part& part = GetPart(PartOf(which), need_aabb, scene);
  auto& slot = cache[which];
  if (slot) return *slot;
  slot = std::make_unique<Workload>();
  Workload& w = *slot;
  w.part = &part;
  const AccessibilityOracle& oracle = *part.oracles[0];
  const std::vector<Vec3> sphere = SphereDirections(DirectionsFor(which));
  const int64_t faces = static_cast<int64_t>(part.mesh.faces.size());
  const int64_t stride = std::max<int64_t>(1, faces / kMaxSamples);
  for (int64_t f = 0; f < faces; f += stride) {
    const Vec3 n = FaceNormal(part.mesh, f);
    if (SquaredNorm(n) == 0) continue;
    w.first_ray.push_back(static_cast<int>(w.origins.size()));
    w.points.push_back(FaceCentroid(part.mesh, f));
    w.normals.push_back(n);
    const bool clear = oracle.StartClear(w.points.back(), n);
    w.start_blocked += !clear;
    w.settled.push_back(oracle.BelowTangentPlane(w.points.back(), n));
    for (const Vec3& d : sphere) {
      if (Dot(d, n) < 0) continue;
      w.origins.push_back(w.points.back() + n * oracle.centre_offset());
      w.near_origins.push_back(w.points.back() + n * (2.0 * oracle.tolerance()));
      w.directions.push_back(d);
      w.rays_cast += clear;
    }
  }
  w.first_ray.push_back(static_cast<int>(w.origins.size()));
  return w;
}

void Report(benchmark::State& state, const Workload& w, int64_t blocked, const AccessibilityOracle* oracle = nullptr) {
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(w.origins.size()));
  state.counters["rays"] = static_cast<double>(w.origins.size());
  state.counters["blocked"] = static_cast<double>(blocked);
  state.counters["faces"] = static_cast<double>(w.part->mesh.faces.size());
  state.counters["start_blocked"] = static_cast<double>(w.start_blocked);
  state.counters["rays_cast"] = static_cast<double>(w.rays_cast);
  if (oracle != nullptr) {
    const AccessSceneStats& s = oracle->stats();
    state.counters["capsules"] = static_cast<double>(s.capsules);
    state.counters["strips"] = static_cast<double>(s.strips);
    state.counters["patches"] = static_cast<double>(s.patches);
    state.counters["culled_edges"] = static_cast<double>(s.culled_edges);
    for (int k = 0; k < 3; ++k) {
      if (oracle == w.part->oracles[k].get()) state.counters["build_s"] = w.part->build_s[k];
    }
    if (oracle == w.part->oracles[0].get()) {
      state.counters["hemisphere_samples"] = static_cast<double>(std::count(w.settled.begin(), w.settled.end(), 1));
    }
  }
}

// The accessibility stage's own query: tangent-plane test, start check and one rtcOccluded1M
// stream per sample against the part inflated by r (second argument: 0 default oracle, 1 culled
// scene without the tangent-plane test, 2 full capsules without it).
void BM_ConfigSpaceCasts(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(1));
  Workload& w = Get(static_cast<int>(state.range(0)), false, scene);
  const AccessibilityOracle* oracle = w.part->oracles[scene].get();
  std::vector<uint8_t> out(kMaxDirections);
  int64_t blocked = 0;
  for (auto _ : state) {
    blocked = 0;
    for (size_t s = 0; s + 1 < w.first_ray.size(); ++s) {
      const int begin = w.first_ray[s], count = w.first_ray[s + 1] - begin;
      oracle->AccessibleDirections(w.points[s], w.normals[s], w.directions.data() + begin, count, out.data());
      for (int k = 0; k < count; ++k) blocked += out[k] == 0;
    }
    benchmark::DoNotOptimize(blocked);
  }
  Report(state, w, blocked, oracle);
}

// Times `holds(point, normal)` once per sample of the workload; reports samples per second and
// how many samples it holds for.
template <typename Predicate>
void TimePerSample(benchmark::State& state, const Workload& w, Predicate holds) {
  int64_t count = 0;
  for (auto _ : state) {
    count = 0;
    for (size_t s = 0; s < w.points.size(); ++s) count += holds(w.points[s], w.normals[s]);
    benchmark::DoNotOptimize(count);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(w.points.size()));
  state.counters["holds"] = static_cast<double>(count);
}

// The start check alone (one point query per sample), to split the cost above.
void BM_StartCheck(benchmark::State& state) {
  const Workload& w = Get(static_cast<int>(state.range(0)), false);
  const AccessibilityOracle& oracle = *w.part->oracles[0];
  TimePerSample(state, w, [&](const Vec3& p, const Vec3& n) { return oracle.StartClear(p, n); });
}

// The tangent-plane test alone (support_plane.h), once per sample.
void BM_TangentPlaneTest(benchmark::State& state) {
  const Workload& w = Get(static_cast<int>(state.range(0)), false);
  const AccessibilityOracle& oracle = *w.part->oracles[0];
  TimePerSample(state, w, [&](const Vec3& p, const Vec3& n) { return oracle.BelowTangentPlane(p, n); });
}

// The tangent-plane test's vertex tree built alone (part of the oracle's build).
void BM_VertexTreeBuild(benchmark::State& state) {
  const Part& part = GetPart(static_cast<int>(state.range(0)), false, 0);
  int64_t points = 0;
  for (auto _ : state) {
    const visibility_internal::VertexBoxTree tree(part.mesh);
    points = tree.point_count();
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
}

// The same rays, one Accessible() call each (rtcOccluded1 + point query per ray).
void BM_ConfigSpaceSingleRays(benchmark::State& state) {
  Workload& w = Get(static_cast<int>(state.range(0)), false);
  int64_t blocked = 0;
  for (auto _ : state) {
    blocked = 0;
    for (size_t s = 0; s + 1 < w.first_ray.size(); ++s) {
      for (int r = w.first_ray[s]; r < w.first_ray[s + 1]; ++r) {
        blocked += !w.part->oracles[0]->Accessible(w.points[s], w.normals[s], w.directions[r]);
      }
    }
    benchmark::DoNotOptimize(blocked);
  }
  Report(state, w, blocked);
}

// The loop of the plain-triangle references: rtcOccluded1 (RayCaster::Occluded) per ray from
// `origins` along the workload's directions, skipping the rays of settled samples if asked.
void TimeOccluded(benchmark::State& state, const Workload& w, const RayCaster& caster, const std::vector<Vec3>& origins,
                  bool skip_settled) {
  int64_t blocked = 0;
  for (auto _ : state) {
    blocked = 0;
    for (size_t s = 0; s + 1 < w.first_ray.size(); ++s) {
      if (skip_settled && w.settled[s]) continue;
      for (int r = w.first_ray[s]; r < w.first_ray[s + 1]; ++r) {
        blocked += caster.Occluded(origins[r], w.directions[r]);
      }
    }
    benchmark::DoNotOptimize(blocked);
  }
  Report(state, w, blocked);
}

// Plain Embree: rtcOccluded1 from the same origins along the same directions, plain triangles.
void BM_PlainEmbreeOccluded(benchmark::State& state) {
  const Workload& w = Get(static_cast<int>(state.range(0)), false);
  TimeOccluded(state, w, *w.part->caster, w.origins, false);
}

// Reference (not a correct scene): the same rays against the offset faces alone, unshared
// vertices as in the inflated scene, no start check: what the part of every exact scene that
// the rays start on costs by itself. Second argument 1: only the rays the default oracle casts
// (samples not under their tangent plane); rays/s still counts every ray, as for the default
// oracle.
void BM_OffsetFacesOnly(benchmark::State& state) {
  const bool skip_settled = state.range(1) != 0;
  Workload& w = Get(static_cast<int>(state.range(0)), false);
  if (!w.part->offset_caster) {
    TriangleMesh offset;
    const double rho = w.part->oracles[0]->clearance_radius();
    for (size_t f = 0; f < w.part->mesh.faces.size(); ++f) {
      const Vec3 n = FaceNormal(w.part->mesh, static_cast<int32_t>(f));
      if (SquaredNorm(n) == 0) continue;
      const int32_t base = static_cast<int32_t>(offset.vertices.size());
      for (int k = 0; k < 3; ++k) offset.vertices.push_back(w.part->mesh.vertices[w.part->mesh.faces[f][k]] + n * rho);
      offset.faces.push_back({base, base + 1, base + 2});
    }
    w.part->offset_caster = std::move(*RayCaster::Build(offset));
  }
  TimeOccluded(state, w, *w.part->offset_caster, w.origins, skip_settled);
}

// Reference: plain Embree with the same directions from p + 2 delta n, as close to the plain
// surface as the configuration-space rays start to the inflated one (the plain loop above
// starts r above the surface, where the BVH is sparser).
void BM_PlainEmbreeNearSurface(benchmark::State& state) {
  const Workload& w = Get(static_cast<int>(state.range(0)), false);
  TimeOccluded(state, w, *w.part->caster, w.near_origins, false);
}

// CGAL AABB tree (GPL, bench only): do_intersect with the same rays, plain triangles.
void BM_CgalAabbDoIntersect(benchmark::State& state) {
  Workload& w = Get(static_cast<int>(state.range(0)), true);
  int64_t blocked = 0;
  for (auto _ : state) {
    blocked = 0;
    for (size_t r = 0; r < w.origins.size(); ++r) {
      const Vec3& o = w.origins[r];
      const Vec3& d = w.directions[r];
      blocked += w.part->aabb->do_intersect(K::Ray_3(K::Point_3(o.x, o.y, o.z), K::Vector_3(d.x, d.y, d.z)));
    }
    benchmark::DoNotOptimize(blocked);
  }
  Report(state, w, blocked);
}

// The whole visibility stage on a ~100k-face torus with r = 1, D directions, every core:
// oracle build, face-centroid samples, maps, cones. Arguments: D, refinement levels, scene
// (as for the casts: 0 default, 1 culled scene only, 2 full capsules).
void BM_VisibilityStage100k(benchmark::State& state) {
  const AccessSceneOptions scene = SceneFor(static_cast<int>(state.range(2)));
  const TriangleMesh mesh = Torus(20, 8, 400, 125);  // 100,000 faces
  VisibilityMapOptions options;
  options.directions = static_cast<int>(state.range(0));
  options.refine_levels = static_cast<int>(state.range(1));
  double build_s = 0, maps_s = 0, cones_s = 0;
  int64_t rays = 0, nowhere = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto oracle = AccessibilityOracle::Build(mesh, ToolSpec{1.0, 0, 0}, AccessTolerance{}, scene);
    const auto t1 = std::chrono::steady_clock::now();
    const SurfaceSamples samples = *SampleSurface(mesh, {});
    const DirectionSet directions(options.directions, options.refine_neighbours);
    auto maps = ComputeVisibilityMaps(**oracle, samples, directions, options);
    const auto t2 = std::chrono::steady_clock::now();
    auto cones = FitVisibilityCones(*maps, samples, directions);
    const auto t3 = std::chrono::steady_clock::now();
    build_s = std::chrono::duration<double>(t1 - t0).count();
    maps_s = std::chrono::duration<double>(t2 - t1).count();
    cones_s = std::chrono::duration<double>(t3 - t2).count();
    rays = 0;
    nowhere = 0;
    for (int64_t s = 0; s < samples.size(); ++s) {
      for (const Vec3& d : directions.directions()) rays += Dot(d, samples.normals[s]) >= 0;
      rays += static_cast<int64_t>((*maps)[s].refined_directions.size());
      nowhere += (*cones)[s].accessible_from_nowhere;
    }
  }
  state.counters["build_s"] = build_s;
  state.counters["maps_s"] = maps_s;
  state.counters["cones_s"] = cones_s;
  state.counters["rays"] = static_cast<double>(rays);
  state.counters["nowhere"] = static_cast<double>(nowhere);
}

BENCHMARK(BM_ConfigSpaceCasts)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2}})
    ->ArgsProduct({{3, 4}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StartCheck)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TangentPlaneTest)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VertexTreeBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ConfigSpaceSingleRays)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlainEmbreeOccluded)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OffsetFacesOnly)->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlainEmbreeNearSurface)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CgalAabbDoIntersect)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VisibilityStage100k)
    ->Args({128, 0, 0})
    ->Args({128, 0, 1})
    ->Args({128, 0, 2})
    ->Args({256, 2, 0})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace sp

BENCHMARK_MAIN();
