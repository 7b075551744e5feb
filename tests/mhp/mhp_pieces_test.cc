// The pieces of the sweep, each against a plain reference: the sliding window against
// sums and intersections recomputed from scratch, the circle order against atan2, the separable
// assignments against every line through the circle's units (and the zonotope property the
// search's bounds rely on), and the on-circle search against evaluating all 2^k assignments.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "core/common/angles.h"
#include "core/mhp/circle_candidates.h"
#include "core/mhp/circle_order.h"
#include "core/mhp/merged_instance.h"
#include "core/mhp/on_circle_search.h"
#include "core/mhp/separable_assignments.h"
#include "core/mhp/sliding_window.h"
#include "gtest/gtest.h"
#include "tests/mhp/mhp_test_util.h"

namespace sp::mhp_internal {
namespace {

using testing_util::RandomConvexDual;
using testing_util::RandomUnit;

TEST(SlidingWindow, SumAndDualMatchTheWindowRecomputedFromScratch) {
  std::mt19937_64 rng(11);
  std::vector<Ray> rays;
  for (int i = 0; i < 12; ++i) {
    const Vec3 n = RandomUnit(rng);
    rays.push_back({{i}, n * (1.0 + i), 1.0 + i, RandomConvexDual(rng, Vec3{0, 0, 1} + n * 0.3), i});
  }
  std::vector<Vec3> probes;
  for (int i = 0; i < 200; ++i) probes.push_back(RandomUnit(rng));
  WindowAggregate window(&rays);
  for (int trial = 0; trial < 3; ++trial) {
    window.Reset();
    int begin = 0, end = 0;  // the window holds [begin, end) of the doubled sequence
    for (int step = 0; step < 60; ++step) {
      if (end < begin + 12 && end < 24 && (end == begin || rng() % 3 != 0)) {
        window.Push(end++);
      } else if (end > begin) {
        ASSERT_EQ(window.Front(), begin);
        window.Pop();
        ++begin;
      }
      Vec3 sum;
      SphericalPolygon dual;
      for (int i = begin; i < end; ++i) {
        sum += rays[i % 12].sum;
        dual = dual.Intersect(rays[i % 12].dual);
      }
      EXPECT_NEAR(Norm(window.Sum() - sum), 0.0, 1e-12 * (1.0 + Norm(sum)));
      const SphericalPolygon got = window.Dual();
      ASSERT_EQ(got.IsEmpty(), dual.IsEmpty()) << "step " << step;
      for (const Vec3& p : probes) EXPECT_EQ(got.Contains(p), dual.Contains(p));
    }
  }
}

// k unit directions in the plane z = 0 (with some exact antipodes), on the circle with pole
// dirs[pole_a] x dirs[pole_b] = +z.
struct PlanarCircle {
  std::vector<Vec3> dirs;  // [0] = x axis, [1] = y axis (the poles), then the units
  std::vector<int> units;
};

PlanarCircle MakeCircle(std::mt19937_64& rng, int k) {
  PlanarCircle c;
  c.dirs = {{1, 0, 0}, {0, 1, 0}};
  std::uniform_real_distribution<double> angle(0.0, 2 * kPi);
  for (int i = 0; i < k; ++i) {
    Vec3 u;
    if (i > 0 && rng() % 4 == 0) {
      u = -c.dirs[c.units[rng() % c.units.size()]];  // an exact antipode
      bool seen = false;
      for (int j : c.units) seen = seen || c.dirs[j] == u;
      if (seen) u = {std::cos(angle(rng)), std::sin(angle(rng)), 0};
    } else {
      const double a = angle(rng);
      u = {std::cos(a), std::sin(a), 0};
    }
    c.units.push_back(static_cast<int>(c.dirs.size()));
    c.dirs.push_back(u);
  }
  return c;
}

TEST(CircleOrder, IsTheAtan2OrderStartingAtUnitZero) {
  std::mt19937_64 rng(5);
  CircleOrder order;
  for (int trial = 0; trial < 50; ++trial) {
    const PlanarCircle c = MakeCircle(rng, 4 + trial % 9);
    order.Build(c.dirs, c.units, 0, 1);
    const size_t k = c.units.size();
    ASSERT_EQ(order.size(), k);
    ASSERT_EQ(order.order().size(), k);
    auto angle = [&](size_t p) {
      const Vec3& u = c.dirs[c.units[p]];
      const Vec3& u0 = c.dirs[c.units[0]];
      double a = std::atan2(u.y, u.x) - std::atan2(u0.y, u0.x);
      while (a < 0) a += 2 * kPi;
      while (a >= 2 * kPi) a -= 2 * kPi;
      return a;
    };
    EXPECT_EQ(order.order()[0], 0u);
    for (size_t i = 1; i < k; ++i) EXPECT_LT(angle(order.order()[i - 1]), angle(order.order()[i])) << trial;
    for (size_t x = 0; x < k; ++x) {
      for (size_t y = 0; y < k; ++y) {
        const Vec3 &a = c.dirs[c.units[x]], &b = c.dirs[c.units[y]];
        const double z = a.x * b.y - a.y * b.x;
        const int expected = (x == y || a == -b) ? 0 : (z > 0 ? 1 : -1);
        EXPECT_EQ(order.Row(x)[y], expected) << x << " " << y;
      }
    }
  }
}

// Side-1 masks of every assignment a line through some unit gives (each unit on the line either
// way), computed directly from coordinates.
std::set<uint32_t> LineAssignments(const PlanarCircle& c, const std::vector<size_t>& set) {
  std::set<uint32_t> out;
  for (size_t i : set) {
    const Vec3& l = c.dirs[c.units[i]];
    std::vector<size_t> on_line;
    uint32_t left = 0, right = 0;
    for (size_t q = 0; q < set.size(); ++q) {
      const Vec3& u = c.dirs[c.units[set[q]]];
      const double z = l.x * u.y - l.y * u.x;
      if (set[q] == i || u == -l) {
        on_line.push_back(q);
      } else if (z > 0) {
        left |= 1u << q;
      } else {
        right |= 1u << q;
      }
    }
    for (uint32_t t = 0; t < (1u << on_line.size()); ++t) {
      uint32_t ties = 0;
      for (size_t b = 0; b < on_line.size(); ++b) {
        if ((t >> b) & 1) ties |= 1u << on_line[b];
      }
      out.insert(left | ties);
      out.insert(right | ties);
    }
  }
  return out;
}

TEST(SeparableAssignments, AreExactlyTheAssignmentsOfLinesThroughTheUnits) {
  std::mt19937_64 rng(9);
  CircleOrder order;
  SeparableAssignments separable;
  for (int trial = 0; trial < 60; ++trial) {
    const PlanarCircle c = MakeCircle(rng, 4 + trial % 10);
    order.Build(c.dirs, c.units, 0, 1);
    std::vector<Vec3> weighted;
    for (int j : c.units) weighted.push_back(c.dirs[j] * (0.5 + (rng() % 100) / 50.0));
    // The whole circle, and a subset of at least four units in scrambled order.
    std::vector<size_t> set;
    for (size_t p = 0; p < c.units.size(); ++p) set.push_back(p);
    std::shuffle(set.begin(), set.end(), rng);
    if (trial % 2 == 1 && set.size() > 5) set.resize(set.size() - 2);
    std::vector<Separable> candidates;
    Vec3 total;
    separable.Enumerate(order, weighted, set, &candidates, &total);
    std::set<uint32_t> got;
    std::vector<uint8_t> flags;
    for (const Separable& s : candidates) {
      SeparableAssignments::FlagsOf(order, set, s, &flags);
      uint32_t mask = 0;
      Vec3 s1;
      for (size_t q = 0; q < set.size(); ++q) {
        if (flags[q]) {
          mask |= 1u << q;
          s1 += weighted[set[q]];
        }
      }
      EXPECT_NEAR(Norm(s.s1 - s1), 0.0, 1e-12 * (1.0 + Norm(total)));
      got.insert(mask);
    }
    EXPECT_EQ(got, LineAssignments(c, set)) << "trial " << trial;
  }
}

// The on-circle search's bounds maximise a convex function of the side-1 sum over the separable
// assignments only: the maximum over all 2^n subsets is attained there (a zonotope's vertices).
TEST(SeparableAssignments, HoldTheMaximumOfAConvexFunctionOverAllSubsets) {
  std::mt19937_64 rng(3);
  CircleOrder order;
  SeparableAssignments separable;
  for (int trial = 0; trial < 40; ++trial) {
    const PlanarCircle c = MakeCircle(rng, 4 + trial % 8);
    order.Build(c.dirs, c.units, 0, 1);
    std::vector<Vec3> weighted;
    for (int j : c.units) weighted.push_back(c.dirs[j] * (0.5 + (rng() % 100) / 50.0));
    std::vector<size_t> set;
    for (size_t p = 0; p < c.units.size(); ++p) set.push_back(p);
    const Vec3 t1 = RandomUnit(rng) * 2.0, t2 = RandomUnit(rng) * 2.0;
    std::vector<Separable> candidates;
    Vec3 total;
    separable.Enumerate(order, weighted, set, &candidates, &total);
    auto f = [&](const Vec3& s1) { return Norm(t1 + s1) + Norm(t2 + total - s1); };
    double best_separable = 0.0, best_all = 0.0;
    for (const Separable& s : candidates) best_separable = std::max(best_separable, f(s.s1));
    for (uint32_t mask = 0; mask < (1u << set.size()); ++mask) {
      Vec3 s1;
      for (size_t q = 0; q < set.size(); ++q) {
        if ((mask >> q) & 1) s1 += weighted[q];
      }
      best_all = std::max(best_all, f(s1));
    }
    EXPECT_NEAR(best_separable, best_all, 1e-12 * best_all) << trial;
  }
}

// A circle of k general-dual units (random convex duals around their normals) and a few
// hemisphere-dual ones: the search (after the separable assignments, as the sweep runs it) finds
// the same E as evaluating every one of the 2^k assignments.
TEST(OnCircleSearch, FindsTheBestOfAllAssignments) {
  std::mt19937_64 rng(17);
  int searched = 0, feasible = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const PlanarCircle c = MakeCircle(rng, 5 + trial % 7);
    MhpInstance instance;
    for (size_t i = 0; i < c.dirs.size(); ++i) {
      const Vec3& n = c.dirs[i];
      instance.normals.push_back(n);
      instance.weights.push_back(0.5 + (rng() % 100) / 50.0);
      instance.duals.push_back(i >= 2 && rng() % 3 != 0 ? RandomConvexDual(rng, n) : SphericalPolygon::Hemisphere(n));
    }
    auto merged = MergeInstance(instance);
    ASSERT_TRUE(merged.ok()) << merged.status();
    ASSERT_EQ(merged->dirs.size(), c.dirs.size());
    OnCircle circle;
    circle.Set(*merged, 0, 1, c.units);
    const SphericalPolygon whole;
    const SideBase base = [&](int) -> const SphericalPolygon& { return whole; };
    const std::vector<int> none(circle.units.size(), -1);

    MhpStats exhaustive_stats;
    Best exhaustive;
    CandidateEvaluator all_evaluator(*merged, &exhaustive, &exhaustive_stats);
    std::vector<Separable> every;
    for (uint32_t mask = 0; mask < (1u << circle.units.size()); ++mask) {
      Vec3 s1;
      for (size_t p = 0; p < circle.units.size(); ++p) {
        if ((mask >> p) & 1) s1 += circle.weighted[p];
      }
      every.push_back({s1, SIZE_MAX, 0, mask, SIZE_MAX});
    }
    all_evaluator.Evaluate(circle, base, Vec3{}, Vec3{}, circle.all, every, /*sorted=*/false, none, SplitKey{});

    MhpStats stats;
    Best best;
    CandidateEvaluator evaluator(*merged, &best, &stats);
    SeparableAssignments separable;
    std::vector<Separable> candidates, hemi_candidates;
    Vec3 total;
    separable.Enumerate(circle.order, circle.weighted, circle.all, &candidates, &total);
    evaluator.Evaluate(circle, base, Vec3{}, Vec3{}, circle.all, candidates, /*sorted=*/true, none, SplitKey{});
    if (!circle.general.empty()) {
      separable.Enumerate(circle.order, circle.weighted, circle.hemi, &hemi_candidates, &total);
      MhpOptions options;
      OnCircleSearch search(*merged, options, &evaluator, &best, &stats);
      bool truncated = true;
      ASSERT_TRUE(search
                      .Run(circle, {whole, whole}, Vec3{}, Vec3{}, hemi_candidates, StopToken{}, SplitKey{0, 0, 1, 0},
                           &truncated)
                      .ok());
      EXPECT_FALSE(truncated);
      searched += stats.branch_nodes > 0;
    }
    ASSERT_EQ(best.feasible, exhaustive.feasible) << trial;
    feasible += exhaustive.feasible;
    if (exhaustive.feasible) {
      EXPECT_NEAR(best.objective, exhaustive.objective, 1e-12 * exhaustive.objective) << trial;
    }
  }
  EXPECT_GT(searched, 5);
  EXPECT_GT(feasible, 5);
}

}  // namespace
}  // namespace sp::mhp_internal
