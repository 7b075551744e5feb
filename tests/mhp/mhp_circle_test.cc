// Circles carrying many normals (a cylinder's side facets all lie on one great circle): the
// sweep against the brute force (every one of the 2^k on-circle assignments) for 13..20
// normals on a circle, and against optima computed independently in the test beyond that
// (25..60 general-dual normals: a planar reference, and instances whose optimum is known by
// construction). The on-circle search must be exact for any k: no truncated circle, proven
// optimal, except when a tiny node budget is asked for.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/common/angles.h"
#include "core/mhp/mhp.h"
#include "gtest/gtest.h"
#include "tests/mhp/mhp_test_util.h"

namespace sp {
namespace {

using testing_util::RandomUnit;
using testing_util::SquareCap;

// k distinct directions exactly in the plane z = 0 (angles from a 72-step grid, so antipodes
// occur), in random index order, plus `extra` random normals off the circle.
MhpInstance EquatorInstance(std::mt19937_64& rng, int k, int extra) {
  std::vector<int> steps(72);
  std::iota(steps.begin(), steps.end(), 0);
  std::shuffle(steps.begin(), steps.end(), rng);
  MhpInstance in;
  for (int i = 0; i < k; ++i) {
    const double a = 2 * kPi * steps[i] / 72.0;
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

// `feasible` (may be null) receives whether the instance is feasible.
void ExpectSweepMatchesBrute(const MhpInstance& in, const std::string& label, bool* feasible = nullptr) {
  auto sweep = SolveMhpSweep(in);
  auto brute = SolveMhpBruteForce(in);
  ASSERT_TRUE(sweep.ok()) << label << ": " << sweep.status();
  ASSERT_TRUE(brute.ok()) << label << ": " << brute.status();
  ASSERT_EQ(sweep->feasible, brute->feasible) << label;
  EXPECT_EQ(sweep->stats.truncated_circles, 0) << label;
  EXPECT_TRUE(sweep->proven_optimal) << label;
  if (feasible != nullptr) *feasible = sweep->feasible;
  if (sweep->feasible) {
    EXPECT_NEAR(sweep->objective, brute->objective, 1e-9 * (1 + brute->objective)) << label;
    // Both agree with the value recomputed from the instance, at sides that are their optimum.
    EXPECT_NEAR(testing_util::IndependentObjective(in, sweep->sides), sweep->objective, 1e-9 * (1 + brute->objective))
        << label;
    EXPECT_NEAR(testing_util::IndependentObjective(in, brute->sides), brute->objective, 1e-9 * (1 + brute->objective))
        << label;
    std::mt19937_64 rng(in.normals.size());
    testing_util::ExpectSidesLocallyOptimal(in, sweep->sides, rng, 1e-9);
  }
}

// The largest k of the test below. Under AddressSanitizer (CI's second pass) the brute force's
// 2^20 assignments take minutes, the longest test of that pass by far; the Release pass runs k = 20.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kLargestCircle = 17;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr int kLargestCircle = 17;
#else
constexpr int kLargestCircle = 20;
#endif
#else
constexpr int kLargestCircle = 20;
#endif

TEST(MhpCircle, ThirteenToTwentyHemisphereDualNormalsOnOneCircleMatchBruteForce) {
  // The brute force's 2^k assignments make this the slow test: k = 13..16, and one k = 20 (17
  // under AddressSanitizer).
  std::mt19937_64 rng(1313);
  for (int trial = 0; trial < 9; ++trial) {
    const int k = trial == 8 ? kLargestCircle : 13 + trial % 4;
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
    bool ok = false;
    ExpectSweepMatchesBrute(in, "trial " + std::to_string(trial) + " k " + std::to_string(k), &ok);
    if (HasFatalFailure()) return;
    feasible += ok ? 1 : 0;
  }
  EXPECT_GT(feasible, 0);
}

TEST(MhpCircle, FourteenToTwentyNormalsAllWithPolygonDualsMatchBruteForce) {
  // Every on-circle dual general (more than the old limit of 12): the branch and bound alone.
  std::mt19937_64 rng(1420);
  int feasible = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const int k = trial == 4 ? 20 : 14 + trial;
    MhpInstance in = EquatorInstance(rng, k, static_cast<int>(rng() % 3));
    for (const Vec3& n : in.normals) in.duals.push_back(WideDual(rng, n));
    bool ok = false;
    ExpectSweepMatchesBrute(in, "trial " + std::to_string(trial) + " k " + std::to_string(k), &ok);
    if (HasFatalFailure()) return;
    feasible += ok ? 1 : 0;
  }
  EXPECT_GT(feasible, 2);
}

TEST(MhpCircle, RandomConvexDualsOnOneCircleMatchBruteForce) {
  // A mix of hemispheres, WideDual and narrower tilted 3..6-gons: many side intersections
  // empty, so propagation forces and cuts often.
  std::mt19937_64 rng(616);
  int feasible = 0, trials = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int k = 6 + trial % 11;
    MhpInstance in = EquatorInstance(rng, k, static_cast<int>(rng() % 4));
    for (const Vec3& n : in.normals) {
      const int kind = static_cast<int>(rng() % 4);
      in.duals.push_back(kind == 0   ? SphericalPolygon::Hemisphere(n)
                         : kind == 1 ? testing_util::RandomConvexDual(rng, n)
                                     : WideDual(rng, n));
    }
    bool ok = false;
    ExpectSweepMatchesBrute(in, "trial " + std::to_string(trial) + " k " + std::to_string(k), &ok);
    if (HasFatalFailure()) return;
    feasible += ok ? 1 : 0;
    ++trials;
  }
  EXPECT_GT(feasible, trials / 10);
}

TEST(MhpCircle, EightToTwelvePolygonDualNormalsOnOneCircleMatchBruteForce) {
  std::mt19937_64 rng(77);
  int feasible = 0;
  for (int trial = 0; trial < 20; ++trial) {
    MhpInstance in = EquatorInstance(rng, 8 + trial % 5, 2);
    for (const Vec3& n : in.normals) in.duals.push_back(WideDual(rng, n));
    auto a = SolveMhpSweep(in);
    auto b = SolveMhpBruteForce(in);
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->feasible, b->feasible) << trial;
    EXPECT_EQ(a->stats.truncated_circles, 0);
    EXPECT_TRUE(a->proven_optimal);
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
    const double a = 2 * kPi * i / k + 0.1;  // no facet normal on an axis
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
  const double side_sum = 1.0 / std::sin(kPi / k);
  EXPECT_NEAR(s->objective, 2 * std::sqrt(cap * cap + side_sum * side_sum), 1e-9);
  EXPECT_EQ(s->stats.truncated_circles, 0);
  EXPECT_TRUE(s->proven_optimal);
  EXPECT_GT(s->stats.separable_circles, 0);
}

// Independent optimum for normals that all lie on the circle z = 0 with hemisphere duals:
// the only candidate circle is z = 0 itself, every subset S may go to side 1, and a side's
// value is max over unit u in the plane with u . n >= 0 on the side of t . u (or 0 at the
// pole). Plain trigonometry, no SphericalPolygon. Searched over every arc of the angular order
// (O(k^2) subsets, a superset of the separable ones) — and checked to beat random subsets.
double PlanarSideValue(const std::vector<double>& angles, const std::vector<double>& w, const std::vector<int>& side) {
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
    candidates.push_back(angles[i] + kPi / 2);
    candidates.push_back(angles[i] - kPi / 2);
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
    std::uniform_real_distribution<double> uni(0.0, 2 * kPi), wd(0.2, 2.0);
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

// --- 25..60 general-dual normals on one circle -------------------------------------------------

// A planar model of normals on the circle z = 0 whose duals are lunes H(n_u) ∩ H(g_u) with g_u
// in that plane too, at angle a_u + beta_u (0 < |beta_u| < pi/2). Such a region holds the poles
// +-z (value 0 for an in-plane target) and the in-plane directions of the arc
// I_u = [a_u - pi/2 + max(beta_u, 0), a_u + pi/2 + min(beta_u, 0)], shorter than pi; off-plane
// points are dominated by those. So a side's value is max(0, max over theta in the intersection
// of its members' arcs of t . (cos theta, sin theta)): trigonometry only, no SphericalPolygon.
struct PlanarArc {
  bool full = true;    // no constraint yet
  bool empty = false;  // only the poles remain
  double lo = 0.0;
  double hi = 0.0;
};

PlanarArc IntersectArc(const PlanarArc& c, double lo, double hi) {
  if (c.empty) return c;
  PlanarArc r;
  r.full = false;
  if (c.full) {
    r.lo = lo;
    r.hi = hi;
    return r;
  }
  // Both arcs are shorter than pi: shifted next to c, the intersection is one arc or empty.
  const double shift = 2 * kPi * std::round((c.lo - lo) / (2 * kPi));
  r.lo = std::max(c.lo, lo + shift);
  r.hi = std::min(c.hi, hi + shift);
  r.empty = r.lo > r.hi;
  return r;
}

// max(0, max over theta in c of (tx, ty) . (cos theta, sin theta)).
double ArcSupport(const PlanarArc& c, double tx, double ty) {
  const double r = std::hypot(tx, ty);
  if (r == 0.0 || c.empty) return 0.0;
  if (c.full) return r;
  const double phi = std::atan2(ty, tx);
  const double d = phi - c.lo - 2 * kPi * std::floor((phi - c.lo) / (2 * kPi));
  if (d <= c.hi - c.lo) return r;
  return std::max({0.0, tx * std::cos(c.lo) + ty * std::sin(c.lo), tx * std::cos(c.hi) + ty * std::sin(c.hi)});
}

struct PlanarLunes {
  std::vector<double> angle, weight, lo, hi;
  MhpInstance instance;  // the same normals and lunes for the solvers
};

PlanarLunes RandomPlanarLunes(std::mt19937_64& rng, int k) {
  std::uniform_real_distribution<double> uni(0.0, 2 * kPi), wd(0.2, 2.0), bd(0.3, 1.3);
  PlanarLunes p;
  for (int u = 0; u < k; ++u) {
    const double a = uni(rng);
    const double beta = rng() % 2 ? bd(rng) : -bd(rng);
    p.angle.push_back(a);
    p.weight.push_back(wd(rng));
    p.lo.push_back(a - kPi / 2 + std::max(beta, 0.0));
    p.hi.push_back(a + kPi / 2 + std::min(beta, 0.0));
    const Vec3 n{std::cos(a), std::sin(a), 0.0};
    p.instance.normals.push_back(n);
    p.instance.weights.push_back(p.weight.back());
    p.instance.duals.push_back(
        SphericalPolygon::FromHalfspaces({n, Vec3{std::cos(a + beta), std::sin(a + beta), 0.0}}));
  }
  return p;
}

// The optimum of the planar model over all 2^k assignments (the only circle is z = 0): a
// depth-first search, heaviest unit first, unit 0 fixed on side 1 (E is symmetric in the
// sides). With `bound`, a branch is cut when h1(t1) + h2(t2) + sum over the unassigned u of
// max_s h_{arc_s ∩ I_u}(w_u n_u) cannot beat the best (h: ArcSupport); without, all leaves.
class PlanarReference {
 public:
  PlanarReference(const PlanarLunes& p, bool bound) : p_(p), bound_(bound) {
    for (size_t u = 0; u < p.angle.size(); ++u) order_.push_back(static_cast<int>(u));
    std::sort(order_.begin(), order_.end(),
              [&](int x, int y) { return p.weight[x] != p.weight[y] ? p.weight[x] > p.weight[y] : x < y; });
  }
  double Solve() {
    best_ = 0.0;
    if (order_.empty()) return 0.0;
    const int u = order_[0];
    Search(1, IntersectArc({}, p_.lo[u], p_.hi[u]), {}, Wx(u), Wy(u), 0.0, 0.0);
    return best_;
  }

 private:
  double Wx(int u) const { return p_.weight[u] * std::cos(p_.angle[u]); }
  double Wy(int u) const { return p_.weight[u] * std::sin(p_.angle[u]); }
  void Search(size_t i, const PlanarArc& c1, const PlanarArc& c2, double x1, double y1, double x2, double y2) {
    const double value = ArcSupport(c1, x1, y1) + ArcSupport(c2, x2, y2);
    if (i == order_.size()) {
      best_ = std::max(best_, value);
      return;
    }
    if (bound_) {
      double b = value, scale = std::hypot(x1, y1) + std::hypot(x2, y2);
      for (size_t r = i; r < order_.size(); ++r) {
        const int u = order_[r];
        b += std::max(ArcSupport(IntersectArc(c1, p_.lo[u], p_.hi[u]), Wx(u), Wy(u)),
                      ArcSupport(IntersectArc(c2, p_.lo[u], p_.hi[u]), Wx(u), Wy(u)));
        scale += p_.weight[u];
      }
      if (b + 1e-12 * scale <= best_) return;
    }
    const int u = order_[i];
    Search(i + 1, IntersectArc(c1, p_.lo[u], p_.hi[u]), c2, x1 + Wx(u), y1 + Wy(u), x2, y2);
    Search(i + 1, c1, IntersectArc(c2, p_.lo[u], p_.hi[u]), x1, y1, x2 + Wx(u), y2 + Wy(u));
  }

  const PlanarLunes& p_;
  const bool bound_;
  std::vector<int> order_;
  double best_ = 0.0;
};

TEST(MhpCircle, PlanarLuneReferenceAgreesWithItsExhaustiveFormAndTheBruteForce) {
  // Validates the reference itself: its bound cuts nothing that matters (2^k leaves without
  // it) and its planar model is the problem (the brute force on the same instance).
  std::mt19937_64 rng(1616);
  for (int trial = 0; trial < 4; ++trial) {
    const PlanarLunes p = RandomPlanarLunes(rng, 12 + trial);
    const double with_bound = PlanarReference(p, true).Solve();
    EXPECT_NEAR(with_bound, PlanarReference(p, false).Solve(), 1e-12 * (1 + with_bound));
    auto brute = SolveMhpBruteForce(p.instance);
    ASSERT_TRUE(brute.ok()) << brute.status();
    ASSERT_TRUE(brute->feasible);
    EXPECT_NEAR(brute->objective, with_bound, 1e-9 * (1 + with_bound)) << trial;
  }
}

TEST(MhpCircle, TwentyFiveToSixtyLuneDualNormalsOnOneCircleMatchThePlanarReference) {
  std::mt19937_64 rng(2560);
  for (int k : {25, 25, 40, 40, 60, 60}) {
    const PlanarLunes p = RandomPlanarLunes(rng, k);
    const double reference = PlanarReference(p, true).Solve();
    auto s = SolveMhpSweep(p.instance);
    ASSERT_TRUE(s.ok()) << s.status();
    ASSERT_TRUE(s->feasible);
    EXPECT_TRUE(s->proven_optimal) << "k " << k;
    EXPECT_EQ(s->stats.truncated_circles, 0);
    EXPECT_GT(s->stats.branch_nodes, 0);
    EXPECT_NEAR(s->objective, reference, 1e-9 * (1 + reference)) << "k " << k;
    EXPECT_NEAR(testing_util::IndependentObjective(p.instance, s->sides), s->objective, 1e-9 * (1 + reference));
  }
}

// k normals on z = 0 with labels up / down (both present) and duals SquareCap(+-z). The one feasible
// split (up to swapping sides) puts each label on its own side; its value is
// h_SquareCap(+z)(t_up) + h_SquareCap(-z)(t_down). Interleaved labels make it far from separable.
struct LabelledCircle {
  MhpInstance instance;
  double optimum = 0.0;
};

LabelledCircle RandomLabelledCircle(std::mt19937_64& rng, int k) {
  std::uniform_real_distribution<double> uni(0.0, 2 * kPi), wd(0.2, 2.0);
  const Vec3 up{0, 0, 1}, down{0, 0, -1};
  LabelledCircle lc;
  Vec3 t[2];
  for (int u = 0; u < k; ++u) {
    const double a = uni(rng);
    const int label = u < 2 ? u : static_cast<int>(rng() % 2);
    const Vec3 n{std::cos(a), std::sin(a), 0.0};
    lc.instance.normals.push_back(n);
    lc.instance.weights.push_back(wd(rng));
    lc.instance.duals.push_back(SquareCap(label == 0 ? up : down));
    t[label] += n * lc.instance.weights.back();
  }
  for (int s = 0; s < 2; ++s) {
    const SphericalPolygon cap = SquareCap(s == 0 ? up : down);
    lc.optimum += Dot(*cap.ClosestPoint(t[s]), t[s]);
  }
  return lc;
}

TEST(MhpCircle, FortyAndSixtyLabelledCapDualsFindTheOnlyFeasibleSplit) {
  std::mt19937_64 rng(4060);
  for (int k : {40, 60}) {
    const LabelledCircle lc = RandomLabelledCircle(rng, k);
    auto s = SolveMhpSweep(lc.instance);
    ASSERT_TRUE(s.ok()) << s.status();
    ASSERT_TRUE(s->feasible) << "k " << k;
    EXPECT_TRUE(s->proven_optimal);
    EXPECT_GT(s->stats.forced, 0);  // propagation, not enumeration, found it
    EXPECT_NEAR(s->objective, lc.optimum, 1e-9 * (1 + lc.optimum)) << "k " << k;
  }
}

// The solution is a partition whose directions lie in their members' duals and reproduce the
// objective (independently of how it was found).
void ExpectValidSplit(const MhpInstance& in, const MhpSolution& s) {
  ASSERT_TRUE(s.feasible);
  std::vector<int> seen(in.normals.size(), 0);
  for (const MhpSide& side : s.sides) {
    for (int i : side.members) {
      ++seen[i];
      for (const Vec3& h : in.duals[i].halfspaces()) {
        EXPECT_GE(Dot(Normalized(h), side.direction), -1e-9) << "member " << i;
      }
    }
  }
  EXPECT_EQ(seen, std::vector<int>(in.normals.size(), 1));
  EXPECT_NEAR(testing_util::IndependentObjective(in, s.sides), s.objective, 1e-9 * (1 + std::fabs(s.objective)));
}

TEST(MhpCircle, TinyNodeBudgetReturnsAValidSplitNotProvenOptimal) {
  std::mt19937_64 rng(31);
  const PlanarLunes p = RandomPlanarLunes(rng, 40);
  auto exact = SolveMhpSweep(p.instance);
  ASSERT_TRUE(exact.ok());
  ASSERT_TRUE(exact->proven_optimal);
  for (int64_t budget : {0, 1, 5}) {
    MhpOptions options;
    options.max_branch_nodes = budget;
    auto s = SolveMhpSweep(p.instance, {}, options);
    ASSERT_TRUE(s.ok()) << s.status();
    EXPECT_FALSE(s->proven_optimal) << budget;
    EXPECT_EQ(s->stats.truncated_circles, 1);  // the one circle
    EXPECT_LE(s->stats.branch_nodes, budget);
    ExpectValidSplit(p.instance, *s);
    EXPECT_LE(s->objective, exact->objective + 1e-9 * (1 + exact->objective));
  }
  // Interleaved labels: no separable assignment is feasible, so without the search no split is
  // found, and that is not reported as proven infeasibility.
  const LabelledCircle lc = RandomLabelledCircle(rng, 30);
  MhpOptions none;
  none.max_branch_nodes = 0;
  auto s = SolveMhpSweep(lc.instance, {}, none);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->feasible);
  EXPECT_FALSE(s->proven_optimal);
  EXPECT_NE(s->reason.find("not proven"), std::string::npos) << s->reason;
  none.max_branch_nodes = -1;
  EXPECT_EQ(SolveMhpSweep(lc.instance, {}, none).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace sp
