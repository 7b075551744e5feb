// Circles carrying many normals (a cylinder's side facets all lie on one great circle): the
// sweep against the brute force (every one of the 2^k on-circle assignments) for 13..20
// normals on a circle, and against optima computed independently in the test beyond that.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/mhp/mhp.h"
#include "gtest/gtest.h"
#include "tests/mhp/mhp_test_util.h"

namespace sp {
namespace {

using testing_util::RandomUnit;

// k distinct directions exactly in the plane z = 0 (angles from a 72-step grid, so antipodes
// occur), in random index order, plus `extra` random normals off the circle.
MhpInstance EquatorInstance(std::mt19937_64& rng, int k, int extra) {
  std::vector<int> steps(72);
  std::iota(steps.begin(), steps.end(), 0);
  std::shuffle(steps.begin(), steps.end(), rng);
  MhpInstance in;
  for (int i = 0; i < k; ++i) {
    const double a = 2 * M_PI * steps[i] / 72.0;
    in.normals.push_back({std::cos(a), std::sin(a), 0.0});
  }
  for (int i = 0; i < extra; ++i) in.normals.push_back(RandomUnit(rng));
  std::uniform_real_distribution<double> w(0.1, 3.0);
  for (size_t i = 0; i < in.normals.size(); ++i) in.weights.push_back(w(rng));
  return in;
}

// A dual that is a lune or wedge inside the normal's hemisphere: general (not the hemisphere)
// yet wide enough that many splits stay feasible.
SphericalPolygon WideDual(std::mt19937_64& rng, const Vec3& n) {
  std::vector<Vec3> hs = {n, Normalized(n + RandomUnit(rng) * 0.7)};
  if (rng() % 2) hs.push_back(Normalized(n + RandomUnit(rng) * 0.9));
  return SphericalPolygon::FromHalfspaces(hs);
}

void ExpectSweepMatchesBrute(const MhpInstance& in, const std::string& label) {
  auto sweep = SolveMhpSweep(in);
  auto brute = SolveMhpBruteForce(in);
  ASSERT_TRUE(sweep.ok()) << label << ": " << sweep.status();
  ASSERT_TRUE(brute.ok()) << label << ": " << brute.status();
  ASSERT_EQ(sweep->feasible, brute->feasible) << label;
  EXPECT_EQ(sweep->stats.truncated_circles, 0) << label;
  if (sweep->feasible) {
    EXPECT_NEAR(sweep->objective, brute->objective, 1e-9 * (1 + brute->objective)) << label;
  }
}

TEST(MhpCircle, ThirteenToTwentyHemisphereDualNormalsOnOneCircleMatchBruteForce) {
  // The brute force's 2^k assignments make this the slow test: k = 13..16, and one k = 20.
  std::mt19937_64 rng(1313);
  for (int trial = 0; trial < 9; ++trial) {
    const int k = trial == 8 ? 20 : 13 + trial % 4;
    const MhpInstance in = EquatorInstance(rng, k, static_cast<int>(rng() % 4));
    ExpectSweepMatchesBrute(in, "trial " + std::to_string(trial) + " k " + std::to_string(k));
    if (HasFatalFailure()) return;
  }
}

TEST(MhpCircle, ThirteenToTwentyPolygonDualNormalsOnOneCircleMatchBruteForce) {
  // General duals on the circle (half of them, the rest hemispheres): the branch and bound.
  std::mt19937_64 rng(2020);
  int feasible = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int k = 13 + trial % 3;
    MhpInstance in = EquatorInstance(rng, k, static_cast<int>(rng() % 3));
    for (size_t i = 0; i < in.normals.size(); ++i) {
      in.duals.push_back(i % 2 == 0 && i < 24 ? WideDual(rng, in.normals[i])
                                              : SphericalPolygon::Hemisphere(in.normals[i]));
    }
    ExpectSweepMatchesBrute(in, "trial " + std::to_string(trial) + " k " + std::to_string(k));
    if (HasFatalFailure()) return;
    feasible += SolveMhpSweep(in)->feasible ? 1 : 0;
  }
  EXPECT_GT(feasible, 0);
}

TEST(MhpCircle, UpToTwelvePolygonDualNormalsOnOneCircleAreSearchedExactly) {
  // Up to 12 general-dual normals on the circle the branch and bound is exact (no truncation).
  std::mt19937_64 rng(77);
  int feasible = 0;
  for (int trial = 0; trial < 20; ++trial) {
    MhpInstance in = EquatorInstance(rng, 8 + trial % 5, 2);
    for (const Vec3& n : in.normals) in.duals.push_back(WideDual(rng, n));
    MhpOptions wide;
    wide.max_exhaustive_on_circle = 12;
    auto a = SolveMhpSweep(in, {}, wide);
    auto b = SolveMhpBruteForce(in);
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->feasible, b->feasible) << trial;
    EXPECT_EQ(a->stats.truncated_circles, 0);
    feasible += a->feasible ? 1 : 0;
    if (a->feasible) {
      EXPECT_NEAR(a->objective, b->objective, 1e-9 * (1 + b->objective)) << trial;
    }
  }
  EXPECT_GT(feasible, 5);
}

TEST(MhpCircle, RegularPrismWithCapsReachesTheAnalyticOptimum) {
  // k = 64 side facets (unit weight, z = 0 normals) and two caps of weight W. Upper bound:
  // E <= |t1| + |t2|; the side sums of any split are s and -s (the side normals sum to zero)
  // plus the caps, and |s| <= 1 / sin(pi / k), the largest subset sum of a regular k-gon
  // (k/2 consecutive normals). So E <= 2 sqrt(W^2 + 1 / sin^2(pi / k)), reached by half the
  // sides with one cap each (N = (W z + s) / |...| lies in every member's hemisphere).
  const int k = 64;
  const double cap = 7.5;
  std::mt19937_64 rng(64);
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  MhpInstance in;
  for (int i : order) {
    const double a = 2 * M_PI * i / k + 0.1;  // no facet normal on an axis
    in.normals.push_back({std::cos(a), std::sin(a), 0.0});
    in.weights.push_back(1.0);
  }
  in.normals.insert(in.normals.begin() + 17, Vec3{0, 0, 1});
  in.weights.insert(in.weights.begin() + 17, cap);
  in.normals.push_back({0, 0, -1});
  in.weights.push_back(cap);
  auto s = SolveMhpSweep(in);
  ASSERT_TRUE(s.ok()) << s.status();
  ASSERT_TRUE(s->feasible);
  const double side_sum = 1.0 / std::sin(M_PI / k);
  EXPECT_NEAR(s->objective, 2 * std::sqrt(cap * cap + side_sum * side_sum), 1e-9);
  EXPECT_EQ(s->stats.truncated_circles, 0);
  EXPECT_GT(s->stats.separable_circles, 0);
}

// Independent optimum for normals that all lie on the circle z = 0 with hemisphere duals:
// the only candidate circle is z = 0 itself, every subset S may go to side 1, and a side's
// value is max over unit u in the plane with u . n >= 0 on the side of t . u (or 0 at the
// pole). Plain trigonometry, no SphericalPolygon. Searched over every arc of the angular order
// (O(k^2) subsets, a superset of the separable ones) — and checked to beat random subsets.
double PlanarSideValue(const std::vector<double>& angles, const std::vector<double>& w,
                       const std::vector<int>& side) {
  if (side.empty()) return 0.0;
  double tx = 0, ty = 0;
  for (int i : side) {
    tx += w[i] * std::cos(angles[i]);
    ty += w[i] * std::sin(angles[i]);
  }
  // Feasible directions: the intersection of the half-circles [a_i - pi/2, a_i + pi/2].
  // Candidates for the maximiser of t . u: the direction of t and every half-circle endpoint.
  std::vector<double> candidates = {std::atan2(ty, tx)};
  for (int i : side) {
    candidates.push_back(angles[i] + M_PI / 2);
    candidates.push_back(angles[i] - M_PI / 2);
  }
  double best = 0.0;  // the pole (0, 0, 1) is always feasible
  for (double c : candidates) {
    bool ok = true;
    for (int i : side) ok = ok && std::cos(c - angles[i]) >= -1e-12;
    if (ok) best = std::max(best, tx * std::cos(c) + ty * std::sin(c));
  }
  return best;
}

TEST(MhpCircle, SixtyRandomNormalsOnOneCircleMatchAnIndependentPlanarOptimum) {
  std::mt19937_64 rng(60);
  for (int trial = 0; trial < 3; ++trial) {
    const int k = 60;
    std::uniform_real_distribution<double> uni(0.0, 2 * M_PI), wd(0.2, 2.0);
    std::vector<double> angles(k), w(k);
    MhpInstance in;
    for (int i = 0; i < k; ++i) {
      angles[i] = uni(rng);
      w[i] = wd(rng);
      in.normals.push_back({std::cos(angles[i]), std::sin(angles[i]), 0.0});
      in.weights.push_back(w[i]);
    }
    std::vector<int> order(k);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return angles[a] < angles[b]; });
    auto value = [&](const std::vector<bool>& on1) {
      std::vector<int> s1, s2;
      for (int i = 0; i < k; ++i) (on1[i] ? s1 : s2).push_back(i);
      return PlanarSideValue(angles, w, s1) + PlanarSideValue(angles, w, s2);
    };
    double reference = 0.0;
    for (int start = 0; start < k; ++start) {
      for (int len = 0; len <= k; ++len) {
        std::vector<bool> on1(k, false);
        for (int q = 0; q < len; ++q) on1[order[(start + q) % k]] = true;
        reference = std::max(reference, value(on1));
      }
    }
    for (int r = 0; r < 2000; ++r) {  // no random subset beats the best arc
      std::vector<bool> on1(k);
      for (int i = 0; i < k; ++i) on1[i] = rng() % 2;
      EXPECT_LE(value(on1), reference + 1e-9);
    }
    auto s = SolveMhpSweep(in);
    ASSERT_TRUE(s.ok()) << s.status();
    ASSERT_TRUE(s->feasible);
    EXPECT_NEAR(s->objective, reference, 1e-9 * (1 + reference)) << "trial " << trial;
    EXPECT_EQ(s->stats.truncated_circles, 0);
  }
}

}  // namespace
}  // namespace sp
