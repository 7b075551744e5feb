#include "core/visibility/ray_caster.h"

#include <random>
#include <thread>

#include "core/mesh/part_generators.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

// Brute-force closest hit (Moller-Trumbore in double, either side).
std::optional<RayHit> BruteForceHit(const TriangleMesh& mesh, const Vec3& o, const Vec3& d) {
  std::optional<RayHit> best;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Vec3 a = mesh.vertices[mesh.faces[f][0]], b = mesh.vertices[mesh.faces[f][1]],
               c = mesh.vertices[mesh.faces[f][2]];
    const Vec3 e1 = b - a, e2 = c - a, pv = Cross(d, e2);
    const double det = Dot(e1, pv);
    if (std::fabs(det) < 1e-14) continue;
    const Vec3 tv = o - a;
    const double u = Dot(tv, pv) / det;
    if (u < 0 || u > 1) continue;
    const Vec3 qv = Cross(tv, e1);
    const double v = Dot(d, qv) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = Dot(e2, qv) / det;
    if (t >= 0 && (!best || t < best->t)) best = RayHit{t, static_cast<int32_t>(f)};
  }
  return best;
}

TEST(RayCaster, ClosestHitsMatchBruteForceFromManyThreads) {
  auto mesh = MakePart("torus", {});
  ASSERT_TRUE(mesh.ok());
  auto caster = RayCaster::Build(*mesh);
  ASSERT_TRUE(caster.ok()) << caster.status();
  std::vector<std::thread> threads;
  std::vector<int> mismatches(2, 0), hits(2, 0);
  for (int w = 0; w < 2; ++w) {
    threads.emplace_back([&, w] {
      std::mt19937_64 rng(100 + w);
      std::uniform_real_distribution<double> u(-1, 1);
      for (int q = 0; q < 2000; ++q) {
        const Vec3 o = Vec3{u(rng), u(rng), u(rng)} * 40.0;
        const Vec3 d = Normalized(Vec3{0, 0, 0} - o + Vec3{u(rng), u(rng), u(rng)} * 15.0);
        const auto want = BruteForceHit(*mesh, o, d);
        const auto got = (*caster)->Intersect(o, d);
        EXPECT_EQ((*caster)->Occluded(o, d), got.has_value());
        if (want.has_value() != got.has_value() ||
            (want &&
             (std::fabs(want->t - got->t) > 1e-3 || (want->face != got->face && std::fabs(want->t - got->t) > 1e-5)))) {
          // Grazing edge hits may differ between float and double; count them.
          ++mismatches[w];
        }
        hits[w] += want.has_value();
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_LE(mismatches[0] + mismatches[1], 4);
  EXPECT_GT(hits[0] + hits[1], 1000);
}

TEST(RayCaster, RangeAndBadInput) {
  auto box = MakePart("box", {});
  auto caster = RayCaster::Build(*box);
  ASSERT_TRUE(caster.ok());
  const auto hit = (*caster)->Intersect({20, 15, 50}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 30.0, 1e-4);
  EXPECT_GT(FaceNormal(*box, hit->face).z, 0.99);
  EXPECT_FALSE((*caster)->Intersect({20, 15, 50}, {0, 0, -1}, 0, 29).has_value());
  EXPECT_NEAR((*caster)->Intersect({20, 15, 50}, {0, 0, -1}, 31)->t, 50.0, 1e-4);  // far side
  EXPECT_FALSE((*caster)->Intersect({20, 15, 50}, {0, 0, 0}).has_value());
  TriangleMesh bad = *box;
  bad.faces[2][0] = -1;
  EXPECT_EQ(RayCaster::Build(bad).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace sp
