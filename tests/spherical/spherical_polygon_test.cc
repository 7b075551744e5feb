// SphericalPolygon: degenerate regions, clipping against a from-scratch analysis, and
// ClosestPoint against dense sampling of the region's boundary and interior.
#include "core/spherical/spherical_polygon.h"

#include <cmath>
#include <random>

#include "core/spherical/exact_predicates.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Normalized(Vec3{g(rng), g(rng), g(rng)});
}

TEST(SphericalPolygon, DegenerateRegionsAreNonEmpty) {
  const Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  EXPECT_FALSE(SphericalPolygon().IsEmpty());
  EXPECT_FALSE(SphericalPolygon::Hemisphere(z).IsEmpty());
  const auto circle = SphericalPolygon::FromHalfspaces({z, -z});
  EXPECT_FALSE(circle.IsEmpty());
  EXPECT_TRUE(circle.Contains(x));
  EXPECT_FALSE(circle.Contains(Vec3{1, 0, 1e-300}));
  const auto two_points = SphericalPolygon::FromHalfspaces({x, -x, y, -y});
  EXPECT_TRUE(two_points.Contains(z) && two_points.Contains(-z));
  const auto point = SphericalPolygon::FromHalfspaces({x, -x, y, -y, z});
  EXPECT_TRUE(point.Contains(z));
  EXPECT_FALSE(point.Contains(-z));
  EXPECT_EQ(point.Vertices().size(), 1u);
  const auto arc = SphericalPolygon::FromHalfspaces({z, -z, x, y});
  EXPECT_TRUE(arc.Contains(Vec3{1, 1, 0}));
  EXPECT_FALSE(arc.Contains(Vec3{-1, 1, 0}));
  const auto octant = SphericalPolygon::FromHalfspaces({x, y, z});
  EXPECT_TRUE(octant.IsProperPolygon());
  EXPECT_EQ(octant.Vertices().size(), 3u);
  EXPECT_TRUE(octant.Clip(-x).Contains(y));  // collapses to the arc x = 0
  EXPECT_FALSE(octant.Clip(-x).IsProperPolygon());
  EXPECT_TRUE(SphericalPolygon::FromHalfspaces({x, y, z, Vec3{-1, -1, -1}}).IsEmpty());
  EXPECT_FALSE(SphericalPolygon::FromHalfspaces({x, y, z, Vec3{-1, -1, 0}}).IsEmpty());
}

TEST(SphericalPolygon, ClosestPointOfDegenerateRegions) {
  const Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  const auto p = SphericalPolygon::FromHalfspaces({x, -x, y, -y, z}).ClosestPoint(Vec3{0.3, -0.2, -1});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->z, 1.0, 1e-15);
  const auto h = SphericalPolygon::Hemisphere(z).ClosestPoint(-z);  // every boundary point
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->z, 0.0, 1e-15);
  const auto two = SphericalPolygon::FromHalfspaces({x, -x, y, -y}).ClosestPoint(Vec3{0, 0.1, -1});
  ASSERT_TRUE(two);
  EXPECT_NEAR(two->z, -1.0, 1e-15);
  EXPECT_FALSE(SphericalPolygon::FromHalfspaces({x, y, z, Vec3{-1, -1, -1}}).ClosestPoint(x));
}

TEST(SphericalPolygon, IncrementalClippingMatchesMembershipOfAllHalfspaces) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 centre = RandomUnit(rng);
    std::vector<Vec3> hs;
    const int k = 1 + static_cast<int>(rng() % 12);
    for (int i = 0; i < k; ++i) hs.push_back(centre * 0.5 + RandomUnit(rng));
    const SphericalPolygon poly = SphericalPolygon::FromHalfspaces(hs);
    for (int s = 0; s < 200; ++s) {
      const Vec3 d = RandomUnit(rng);
      bool inside = true;
      for (const Vec3& h : hs) inside = inside && DotSign(h, d) >= 0;
      ASSERT_EQ(poly.Contains(d), inside) << "trial " << trial;
    }
    // ClosestPoint against sampling: no sampled feasible point beats it.
    const Vec3 t = RandomUnit(rng);
    const auto best = poly.ClosestPoint(t);
    ASSERT_EQ(best.has_value(), !poly.IsEmpty());
    if (!best) continue;
    for (const Vec3& h : hs) EXPECT_GE(Dot(Normalized(h), *best), -1e-12);
    for (int s = 0; s < 2000; ++s) {
      const Vec3 d = RandomUnit(rng);
      if (poly.Contains(d)) {
        EXPECT_LE(Dot(t, d), Dot(t, *best) + 1e-12) << "trial " << trial;
      }
    }
  }
}

TEST(SphericalPolygon, DegenerateRegionsOfManyConstraintsKeepAMinimalExactForm) {
  // Integer constraints from {-1, 0, 1}^3 make points, arcs, semicircles and antipodal pairs
  // common. Whatever the number of constraints, a degenerate region keeps at most five
  // half-spaces, and membership still equals that of all constraints on the candidate points
  // of such regions: the cross products of constraint pairs (exact integer vectors).
  std::mt19937_64 rng(2718);
  int degenerate = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Vec3> hs;
    const int k = 2 + static_cast<int>(rng() % 14);
    const bool planar = trial % 3 == 0;  // all normals in z = 0: rank-2 regions
    while (static_cast<int>(hs.size()) < k) {
      const Vec3 v{double(int(rng() % 3) - 1), double(int(rng() % 3) - 1), planar ? 0.0 : double(int(rng() % 3) - 1)};
      if (Norm(v) > 0) hs.push_back(v);
    }
    const SphericalPolygon poly = SphericalPolygon::FromHalfspaces(hs);
    if (!poly.IsEmpty() && !poly.IsProperPolygon() && !poly.IsWholeSphere()) {
      ++degenerate;
      EXPECT_LE(poly.halfspaces().size(), 5u) << "trial " << trial;
    }
    std::vector<Vec3> probes = {{0, 0, 1}, {0, 0, -1}};
    for (const Vec3& a : hs) {
      for (const Vec3& b : hs) {
        probes.push_back(Cross(a, b));
        probes.push_back(Cross(a, b) * -1.0);
      }
      probes.push_back(a);
    }
    for (const Vec3& d : probes) {
      if (Norm(d) == 0) continue;
      bool inside = true;
      for (const Vec3& h : hs) inside = inside && DotSign(h, d) >= 0;
      ASSERT_EQ(poly.Contains(d), inside) << "trial " << trial;
    }
  }
  EXPECT_GT(degenerate, 500);
}

TEST(ExactPredicates, DecideNearlyDegenerateSignsExactly) {
  const Vec3 a{1, 0, 0}, b{0, 1, 0};
  EXPECT_EQ(OrientationSign(a, b, Vec3{1e-300, 1, 1e-320}), 1);
  EXPECT_EQ(OrientationSign(a, b, Vec3{3, 7, 0}), 0);
  const Vec3 c{0.1, 0.2, 0.3};
  EXPECT_EQ(OrientationSign(c, c * 3.0, Vec3{1, 2, 3}), 0);
  EXPECT_TRUE(AreParallel(Vec3{0.1, 0.2, 0.3}, Vec3{0.2, 0.4, 0.6}));
  EXPECT_EQ(CrossDotSign(a, b, a, b), 1);
  EXPECT_EQ(DotSign(Vec3{1, 1e-17, 0}, Vec3{-1e-17, 1, 0}), 0);
}

}  // namespace
}  // namespace sp
