// Closest hits (rtcIntersect1) on the culled inflated scene, which the oracle never asks for
// (it only asks for occlusion): the user-geometry intersect callbacks of the strips and
// patches are checked here against the first contact found by sphere tracing the exact
// distance to the mesh, on rays aimed at vertices, edges and faces from outside.
#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/mesh/part_generators.h"
#include "core/visibility/embree_scene.h"
#include "gtest/gtest.h"
#include "tests/visibility/brute_force_access.h"

namespace sp {
namespace {

using testing::PointTriangleDistance2;
using visibility_internal::AttachInflated;
using visibility_internal::EmbreeDevice;
using visibility_internal::EmbreeScene;
using visibility_internal::InflatedCounts;
using visibility_internal::MakeRay;

double DistanceToMesh(const TriangleMesh& mesh, const Vec3& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : mesh.faces) {
    best = std::min(best, PointTriangleDistance2(q, mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]));
  }
  return std::sqrt(best);
}

// First t >= 0 with dist(o + t d, mesh) <= rho, by sphere tracing (the distance is
// 1-Lipschitz, so a step never passes the first contact); infinity if the ray leaves past
// t_max, NaN if it grazes (the step stalls above the contact: skipped by the caller).
double FirstContact(const TriangleMesh& mesh, double rho, const Vec3& o, const Vec3& d, double t_max) {
  double t = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double gap = DistanceToMesh(mesh, o + d * t) - rho;
    if (gap < 1e-9 * rho) return t;
    t += gap;
    if (t > t_max) return std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// Inside the closed mesh: an odd number of crossings along a long segment in a generic direction.
bool Inside(const TriangleMesh& mesh, const Vec3& q) {
  const Vec3 far = q + Vec3{1000.0, 123.4, 45.6};
  int crossings = 0;
  for (const Face& f : mesh.faces) {
    crossings +=
        testing::SegmentCrossingDepth(q, far, mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]) >= 0;
  }
  return crossings % 2 == 1;
}

struct Counts {
  int64_t compared = 0, strips = 0, patches = 0, misses = 0;
};

void CheckClosestHits(const TriangleMesh& mesh, double rho, int rays, Counts* out) {
  EmbreeDevice device;
  EmbreeScene scene(device.get());
  InflatedCounts counts;
  ASSERT_TRUE(AttachInflated(device, &scene, mesh, SortedEdgeUses(mesh), rho, 30.0, /*two_sided=*/false,
                             /*full_capsules=*/false, StopToken{}, &counts)
                  .ok());
  rtcCommitScene(scene.get());
  ASSERT_TRUE(device.TakeError("test").ok());
  // Attached in this order: offset triangles (0), the groups of strips and patches (1); no
  // capsules or spheres on these smooth closed parts.
  ASSERT_EQ(counts.capsules, 0);
  ASSERT_EQ(counts.spheres, 0);
  ASSERT_GT(counts.strips, 0);
  ASSERT_GT(counts.patches, 0);

  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < rays; ++i) {
    // Target: a vertex (patches), an edge point (strips) or a face point, lifted by rho along
    // its normal, then approached from a random outward direction.
    const Face& f = mesh.faces[i % mesh.faces.size()];
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    Vec3 target;
    switch (i % 3) {
      case 0:
        target = a;
        break;
      case 1:
        target = a + (b - a) * u(rng);
        break;
      default:
        target = (a + b + c) / 3.0;
        break;
    }
    const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(i % mesh.faces.size()));
    Vec3 w = Normalized(Vec3{g(rng), g(rng), g(rng)} + n * 1.5);
    if (Dot(w, n) < 0.2) w = Normalized(w + n);
    const Vec3 origin = target + n * rho + w * 40.0;
    const Vec3 d = -w;
    // The scene is one-sided: rays start outside the solid and outside the inflated part.
    if (Inside(mesh, origin) || DistanceToMesh(mesh, origin) < 1.1 * rho) continue;
    const double want = FirstContact(mesh, rho, origin, d, 200.0);
    if (std::isnan(want)) continue;
    RTCRayHit rayhit;
    rayhit.ray = MakeRay(origin, d, 0.0f, std::numeric_limits<float>::infinity());
    rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene.get(), &context, &rayhit);
    ++out->compared;
    if (std::isinf(want)) {
      ++out->misses;
      EXPECT_EQ(rayhit.hit.geomID, RTC_INVALID_GEOMETRY_ID) << "ray " << i;
      continue;
    }
    ASSERT_NE(rayhit.hit.geomID, RTC_INVALID_GEOMETRY_ID) << "ray " << i << " want t " << want;
    // Float rays 40 units long: agreement to a few float steps of the coordinates.
    EXPECT_NEAR(rayhit.ray.tfar, want, 2e-4 * rho + 1e-5) << "ray " << i;
    const Vec3 hit = origin + d * rayhit.ray.tfar;
    EXPECT_NEAR(DistanceToMesh(mesh, hit), rho, 2e-4 * rho + 1e-5) << "ray " << i;
    if (rayhit.hit.geomID >= 1) {
      // The callbacks' hit record: the outward normal faces the ray, ids are the piece's.
      const Vec3 ng{rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z};
      EXPECT_LT(Dot(ng, d), 0.0) << "ray " << i;
      // ids are the group's, u tells a strip (0) from a patch (1).
      EXPECT_EQ(rayhit.hit.geomID, 1u) << "ray " << i;
      EXPECT_LT(rayhit.hit.primID, static_cast<unsigned>(scene.pieces()->groups.size())) << "ray " << i;
      (rayhit.hit.u == 0.0f ? out->strips : out->patches) += 1;
    }
  }
}

TEST(InflatedSceneIntersect, ClosestHitsMatchSphereTracingOnASphere) {
  Counts counts;
  CheckClosestHits(Icosphere(10, 2), 2.0, 900, &counts);
  RecordProperty("strip_hits", std::to_string(counts.strips));
  RecordProperty("patch_hits", std::to_string(counts.patches));
  EXPECT_GT(counts.compared, 800);
  EXPECT_GT(counts.strips, 50);
  EXPECT_GT(counts.patches, 20);
}

TEST(InflatedSceneIntersect, ClosestHitsMatchSphereTracingOnATorus) {
  Counts counts;
  CheckClosestHits(Torus(20, 8, 48, 16), 1.5, 300, &counts);
  RecordProperty("strip_hits", std::to_string(counts.strips));
  RecordProperty("patch_hits", std::to_string(counts.patches));
  EXPECT_GT(counts.compared, 200);
  EXPECT_GT(counts.strips, 10);
  EXPECT_GT(counts.patches, 5);
}

}  // namespace
}  // namespace sp
