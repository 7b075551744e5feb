// Property and degenerate-family tests of SolveMhpSweep against SolveMhpBruteForce.
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/common/angles.h"
#include "core/mhp/mhp.h"
#include "core/spherical/exact_predicates.h"
#include "gtest/gtest.h"
#include "tbb/task_arena.h"
#include "tests/mhp/mhp_test_util.h"

namespace sp {
namespace {

using testing_util::ExpectSidesLocallyOptimal;
using testing_util::IndependentObjective;
using testing_util::RandomConvexDual;
using testing_util::RandomUnit;

// Checks the solution's own consistency against the instance (not against another solver, and
// not through the solvers' helpers).
void ExpectWellFormed(const MhpInstance& instance, const MhpSolution& s) {
  if (!s.feasible) return;
  const int m = static_cast<int>(instance.normals.size());
  std::vector<int> seen(m, 0);
  for (const MhpSide& side : s.sides) {
    for (int i : side.members) {
      ASSERT_GE(i, 0);
      ASSERT_LT(i, m);
      ++seen[i];
    }
    EXPECT_NEAR(Norm(side.direction), 1.0, 1e-12);
  }
  for (int i = 0; i < m; ++i) EXPECT_EQ(seen[i], 1) << "index " << i;
  // Directions lie in their side's duals (up to the rounding of the returned coordinates).
  for (const MhpSide& side : s.sides) {
    for (int i : side.members) {
      const SphericalPolygon dual =
          instance.duals.empty() ? SphericalPolygon::Hemisphere(instance.normals[i]) : instance.duals[i];
      for (const Vec3& h : dual.halfspaces()) {
        EXPECT_GE(Dot(Normalized(h), side.direction), -1e-9) << "member " << i;
      }
    }
  }
  EXPECT_NEAR(IndependentObjective(instance, s.sides), s.objective, 1e-9 * (1 + std::fabs(s.objective)));
  // Each side's direction is that side's optimum (checked without the solvers' side optimum).
  std::mt19937_64 rng(m);
  ExpectSidesLocallyOptimal(instance, s.sides, rng, 1e-9);
}

void ExpectSameOptimum(const MhpInstance& instance, const std::string& label) {
  auto sweep = SolveMhpSweep(instance);
  auto brute = SolveMhpBruteForce(instance);
  ASSERT_TRUE(sweep.ok()) << label << ": " << sweep.status();
  ASSERT_TRUE(brute.ok()) << label << ": " << brute.status();
  ASSERT_EQ(sweep->feasible, brute->feasible) << label;
  ExpectWellFormed(instance, *sweep);
  ExpectWellFormed(instance, *brute);
  if (sweep->feasible) {
    EXPECT_NEAR(sweep->objective, brute->objective, 1e-9 * (1 + std::fabs(brute->objective))) << label;
  }
}

TEST(MhpSweep, MatchesBruteForceOnRandomHemisphereDuals) {
  std::mt19937_64 rng(20050101);
  for (int trial = 0; trial < 800; ++trial) {
    const int m = static_cast<int>(rng() % 41);
    MhpInstance instance;
    std::uniform_real_distribution<double> w(0.0, 2.0);
    for (int i = 0; i < m; ++i) {
      instance.normals.push_back(RandomUnit(rng));
      instance.weights.push_back(w(rng));
    }
    ExpectSameOptimum(instance, "trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
}

TEST(MhpSweep, MatchesBruteForceOnRandomConvexDuals) {
  std::mt19937_64 rng(77);
  int feasible = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const int m = static_cast<int>(rng() % 41);
    MhpInstance instance;
    for (int i = 0; i < m; ++i) {
      instance.normals.push_back(RandomUnit(rng));
      instance.weights.push_back(1.0 + (rng() % 3));
      instance.duals.push_back(RandomConvexDual(rng, instance.normals.back()));
    }
    ExpectSameOptimum(instance, "trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
    feasible += SolveMhpSweep(instance)->feasible ? 1 : 0;
  }
  // Both outcomes occur, so the comparison exercised feasibility decisions both ways.
  EXPECT_GT(feasible, 100);
  EXPECT_LT(feasible, 1500);
}

// Degenerate families: each builds an instance from a seed; the sweep must match brute force.
struct Family {
  const char* name;
  MhpInstance (*make)(std::mt19937_64& rng);
};

Vec3 Axis(int i, double sign) {
  Vec3 v;
  v[i] = sign;
  return v;
}

MhpInstance BoxFaces(std::mt19937_64&) {
  MhpInstance in;
  for (int i = 0; i < 3; ++i) {
    in.normals.push_back(Axis(i, 1));
    in.normals.push_back(Axis(i, -1));
  }
  return in;
}
MhpInstance BoxFacesWithRandomWeights(std::mt19937_64& rng) {
  MhpInstance in = BoxFaces(rng);
  for (size_t i = 0; i < in.normals.size(); ++i) in.weights.push_back(0.1 + (rng() % 100) / 10.0);
  return in;
}
MhpInstance CubeCornersAndFaces(std::mt19937_64& rng) {
  MhpInstance in = BoxFaces(rng);
  for (int mask = 0; mask < 8; ++mask) {
    in.normals.push_back({mask & 1 ? 1.0 : -1.0, mask & 2 ? 1.0 : -1.0, mask & 4 ? 1.0 : -1.0});
  }
  for (int i = 0; i < 6; ++i) {  // edge midpoints (1,1,0)-type, half of them
    in.normals.push_back({i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, 0.0});
  }
  return in;
}
MhpInstance Duplicates(std::mt19937_64& rng) {
  MhpInstance in;
  const int m = 3 + static_cast<int>(rng() % 10);
  for (int i = 0; i < m; ++i) in.normals.push_back(RandomUnit(rng));
  for (int i = 0; i < m; ++i) in.normals.push_back(in.normals[rng() % m] * 2.5);
  for (size_t i = 0; i < in.normals.size(); ++i) in.weights.push_back(1.0 + (rng() % 4));
  return in;
}
MhpInstance AntipodalPairs(std::mt19937_64& rng) {
  MhpInstance in;
  const int m = 1 + static_cast<int>(rng() % 8);
  for (int i = 0; i < m; ++i) {
    const Vec3 n = RandomUnit(rng);
    in.normals.push_back(n);
    in.normals.push_back(-n);
  }
  for (size_t i = 0; i < in.normals.size(); ++i) in.weights.push_back(1.0 + (rng() % 5));
  return in;
}
MhpInstance ManyOnOneGreatCircle(std::mt19937_64& rng) {
  MhpInstance in;
  const int k = 3 + static_cast<int>(rng() % 7);
  for (int i = 0; i < k; ++i) {
    const double a = 2 * kPi * (rng() % 12) / 12.0;  // repeats and antipodes happen
    in.normals.push_back({std::cos(a), std::sin(a), 0.0});
  }
  const int extra = static_cast<int>(rng() % 4);
  for (int i = 0; i < extra; ++i) in.normals.push_back(RandomUnit(rng));
  for (size_t i = 0; i < in.normals.size(); ++i) in.weights.push_back(1.0 + (rng() % 3));
  return in;
}
MhpInstance AllCoplanar(std::mt19937_64& rng) {
  MhpInstance in;
  const int k = 1 + static_cast<int>(rng() % 9);
  for (int i = 0; i < k; ++i) {
    const double a = 2 * kPi * (rng() % 8) / 8.0;
    in.normals.push_back({0.0, std::cos(a), std::sin(a)});
  }
  return in;
}
MhpInstance TinyInstances(std::mt19937_64& rng) {
  MhpInstance in;
  const int m = static_cast<int>(rng() % 3);  // 0, 1 or 2 normals
  for (int i = 0; i < m; ++i) in.normals.push_back(rng() % 2 ? RandomUnit(rng) : Axis(i, 1));
  return in;
}
MhpInstance OpenHemisphere(std::mt19937_64& rng) {
  MhpInstance in;
  const int m = 1 + static_cast<int>(rng() % 20);
  for (int i = 0; i < m; ++i) {
    Vec3 n = RandomUnit(rng);
    if (n.z <= 0) n.z = -n.z + 0.01;
    in.normals.push_back(n);
  }
  return in;
}
MhpInstance ZeroWeights(std::mt19937_64& rng) {
  MhpInstance in;
  const int m = 1 + static_cast<int>(rng() % 15);
  for (int i = 0; i < m; ++i) {
    in.normals.push_back(RandomUnit(rng));
    in.weights.push_back(rng() % 3 == 0 ? 0.0 : 1.0);
  }
  return in;
}
MhpInstance GridDirections(std::mt19937_64& rng) {
  // Integer directions in {-1,0,1}^3: many exact coplanarities, duplicates after scaling.
  MhpInstance in;
  const int m = 4 + static_cast<int>(rng() % 10);
  while (static_cast<int>(in.normals.size()) < m) {
    const Vec3 v{double(int(rng() % 3) - 1), double(int(rng() % 3) - 1), double(int(rng() % 3) - 1)};
    if (Norm(v) > 0) in.normals.push_back(v);
  }
  return in;
}
MhpInstance GridWithConvexDuals(std::mt19937_64& rng) {
  MhpInstance in = GridDirections(rng);
  for (const Vec3& n : in.normals) {
    // Duals bounded by grid planes too: degenerate (lune, arc, point) intersections appear.
    std::vector<Vec3> hs = {n};
    for (int i = 0; i < 2; ++i) {
      const Vec3 v{double(int(rng() % 3) - 1), double(int(rng() % 3) - 1), double(int(rng() % 3) - 1)};
      if (Dot(v, n) >= 0) hs.push_back(v);
    }
    in.duals.push_back(SphericalPolygon::FromHalfspaces(hs));
  }
  return in;
}

class MhpDegenerate : public ::testing::TestWithParam<Family> {};

TEST_P(MhpDegenerate, SweepMatchesBruteForce) {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 60; ++trial) {
    const MhpInstance instance = GetParam().make(rng);
    ExpectSameOptimum(instance, std::string(GetParam().name) + " trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Families, MhpDegenerate,
    ::testing::Values(Family{"BoxFaces", BoxFaces}, Family{"BoxFacesWithRandomWeights", BoxFacesWithRandomWeights},
                      Family{"CubeCornersAndFaces", CubeCornersAndFaces}, Family{"Duplicates", Duplicates},
                      Family{"AntipodalPairs", AntipodalPairs}, Family{"ManyOnOneGreatCircle", ManyOnOneGreatCircle},
                      Family{"AllCoplanar", AllCoplanar}, Family{"TinyInstances", TinyInstances},
                      Family{"OpenHemisphere", OpenHemisphere}, Family{"ZeroWeights", ZeroWeights},
                      Family{"GridDirections", GridDirections}, Family{"GridWithConvexDuals", GridWithConvexDuals}),
    [](const ::testing::TestParamInfo<Family>& info) { return std::string(info.param.name); });

// The parallel sweep (the default) against MhpOptions::parallel = false, bit for bit: E, both
// directions, both sides' members, feasibility and proven_optimal. Run in an arena of four
// threads (more than the cores of a small machine) so that runs of pivots interleave.
void ExpectParallelEqualsSerial(const MhpInstance& instance, const std::string& label) {
  MhpOptions serial_options;
  serial_options.parallel = false;
  auto serial = SolveMhpSweep(instance, StopToken{}, serial_options);
  ASSERT_TRUE(serial.ok()) << label << ": " << serial.status();
  tbb::task_arena arena(4);
  absl::StatusOr<MhpSolution> parallel;
  arena.execute([&] { parallel = SolveMhpSweep(instance); });
  ASSERT_TRUE(parallel.ok()) << label << ": " << parallel.status();
  ASSERT_EQ(parallel->feasible, serial->feasible) << label;
  EXPECT_EQ(parallel->proven_optimal, serial->proven_optimal) << label;
  EXPECT_EQ(parallel->reason, serial->reason) << label;
  EXPECT_EQ(parallel->objective, serial->objective) << label;
  for (int side = 0; side < 2; ++side) {
    const Vec3& p = parallel->sides[side].direction;
    const Vec3& q = serial->sides[side].direction;
    EXPECT_TRUE(p.x == q.x && p.y == q.y && p.z == q.z) << label << " side " << side;
    EXPECT_EQ(parallel->sides[side].members, serial->sides[side].members) << label << " side " << side;
  }
  // The structural counters do not depend on pruning.
  EXPECT_EQ(parallel->stats.circles, serial->stats.circles) << label;
  EXPECT_EQ(parallel->stats.degenerate_circles, serial->stats.degenerate_circles) << label;
  EXPECT_EQ(parallel->stats.truncated_circles, serial->stats.truncated_circles) << label;
}

TEST_P(MhpDegenerate, ParallelSweepEqualsSerialSweep) {
  std::mt19937_64 rng(54321);
  for (int trial = 0; trial < 60; ++trial) {
    const MhpInstance instance = GetParam().make(rng);
    ExpectParallelEqualsSerial(instance, std::string(GetParam().name) + " trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
}

// Hundreds of normals, so that the pivots split into many runs: hemisphere duals, lunes (the
// machine table), random convex duals (mostly infeasible: no incumbent at all), grid directions
// with many exact ties of E between circles (the tie-break decides), and a circle of 30 lune
// duals plus off-circle normals (the deferred on-circle search).
TEST(MhpSweep, ParallelSweepEqualsSerialSweepOnLargeInstances) {
  std::mt19937_64 rng(2026);
  for (int trial = 0; trial < 10; ++trial) {
    const int m = 100 + static_cast<int>(rng() % 200);
    MhpInstance instance;
    for (int i = 0; i < m; ++i) {
      Vec3 n = RandomUnit(rng);
      if (trial == 3 || trial == 4) {  // integer directions: exact coplanarities and equal E
        n = {double(int(rng() % 5) - 2), double(int(rng() % 5) - 2), double(int(rng() % 3) - 1)};
        if (Norm(n) == 0) n = {0, 0, 1};
      }
      if (trial >= 8 && i < 30) {  // one circle of general duals
        const double a = 2 * kPi * (rng() % 1000) / 1000.0;
        n = {std::cos(a), std::sin(a), 0.0};
      }
      instance.normals.push_back(n);
      instance.weights.push_back(trial == 4 ? 1.0 : 0.5 + (rng() % 100) / 50.0);
      switch (trial % 4) {
        case 1:
          instance.duals.push_back(SphericalPolygon::FromHalfspaces({n, Vec3{0, 0, 1}}));
          break;
        case 2:
          instance.duals.push_back(RandomConvexDual(rng, Normalized(n)));
          break;
        default:
          instance.duals.push_back(SphericalPolygon::Hemisphere(n));
          break;
      }
      if (trial >= 8 && i < 30) {
        const double b = (rng() % 2 ? 1.0 : -1.0) * (0.3 + (rng() % 100) / 100.0);
        const Vec3 g{n.x * std::cos(b) - n.y * std::sin(b), n.x * std::sin(b) + n.y * std::cos(b), 0.0};
        instance.duals.back() = SphericalPolygon::FromHalfspaces({n, g});
      }
    }
    ExpectParallelEqualsSerial(instance, "trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
}

// The parallel sweep against the brute force on instances of 100 to 200 normals (the brute force
// is O(m^3) and more: about as far as a test can afford): hemisphere duals, lunes, random convex
// duals and integer directions with exact coplanarities and ties of E.
TEST(MhpSweep, ParallelSweepMatchesBruteForceUpTo200Normals) {
  std::mt19937_64 rng(200);
  int feasible = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const int m = trial % 2 == 0 ? 200 : 100 + static_cast<int>(rng() % 100);
    MhpInstance instance;
    for (int i = 0; i < m; ++i) {
      Vec3 n = RandomUnit(rng);
      if (trial % 4 == 3) {
        n = {double(int(rng() % 5) - 2), double(int(rng() % 5) - 2), double(int(rng() % 3) - 1)};
        if (Norm(n) == 0) n = {0, 0, 1};
      }
      instance.normals.push_back(n);
      instance.weights.push_back(0.5 + (rng() % 100) / 50.0);
      switch (trial % 4) {
        case 1:
          instance.duals.push_back(SphericalPolygon::FromHalfspaces({n, Vec3{0, 0, 1}}));
          break;
        case 2:
          instance.duals.push_back(RandomConvexDual(rng, Normalized(n)));
          break;
        default:
          instance.duals.push_back(SphericalPolygon::Hemisphere(n));
          break;
      }
    }
    const std::string label = "trial " + std::to_string(trial) + " m " + std::to_string(m);
    tbb::task_arena arena(4);
    absl::StatusOr<MhpSolution> sweep;
    arena.execute([&] { sweep = SolveMhpSweep(instance); });
    auto brute = SolveMhpBruteForce(instance);
    ASSERT_TRUE(sweep.ok()) << label << ": " << sweep.status();
    ASSERT_TRUE(brute.ok()) << label << ": " << brute.status();
    ASSERT_EQ(sweep->feasible, brute->feasible) << label;
    ExpectWellFormed(instance, *sweep);
    ExpectWellFormed(instance, *brute);
    if (sweep->feasible) {
      ++feasible;
      EXPECT_NEAR(sweep->objective, brute->objective, 1e-9 * (1 + std::fabs(brute->objective))) << label;
    }
  }
  EXPECT_GE(feasible, 4);  // the comparison covered optima, not only infeasibility
}

// A node budget that cuts the on-circle search short: the searches run after the pivots, in the
// serial order, so the truncated answer is the same with threads too.
TEST(MhpSweep, ParallelSweepEqualsSerialSweepWhenTheNodeBudgetRunsOut) {
  std::mt19937_64 rng(99);
  MhpInstance instance;
  for (int i = 0; i < 40; ++i) {
    const double a = 2 * kPi * (rng() % 1000) / 1000.0;
    const Vec3 n{std::cos(a), std::sin(a), 0.0};
    const double b = (rng() % 2 ? 1.0 : -1.0) * (0.3 + (rng() % 100) / 100.0);
    instance.normals.push_back(n);
    instance.weights.push_back(0.2 + (rng() % 100) / 50.0);
    instance.duals.push_back(SphericalPolygon::FromHalfspaces({n, Vec3{std::cos(a + b), std::sin(a + b), 0.0}}));
  }
  for (int i = 0; i < 20; ++i) instance.normals.push_back(RandomUnit(rng));
  instance.weights.resize(instance.normals.size(), 1.0);
  for (size_t i = 40; i < instance.normals.size(); ++i) {
    instance.duals.push_back(SphericalPolygon::Hemisphere(instance.normals[i]));
  }
  for (const int64_t budget : {int64_t{3}, int64_t{40}}) {
    MhpOptions options;
    options.max_branch_nodes = budget;
    options.parallel = false;
    auto serial = SolveMhpSweep(instance, StopToken{}, options);
    ASSERT_TRUE(serial.ok()) << serial.status();
    EXPECT_FALSE(serial->proven_optimal) << budget;
    options.parallel = true;
    tbb::task_arena arena(4);
    absl::StatusOr<MhpSolution> parallel;
    arena.execute([&] { parallel = SolveMhpSweep(instance, StopToken{}, options); });
    ASSERT_TRUE(parallel.ok()) << parallel.status();
    EXPECT_EQ(parallel->proven_optimal, serial->proven_optimal) << budget;
    EXPECT_EQ(parallel->objective, serial->objective) << budget;
    EXPECT_EQ(parallel->sides[0].members, serial->sides[0].members) << budget;
    EXPECT_EQ(parallel->stats.truncated_circles, serial->stats.truncated_circles) << budget;
    EXPECT_EQ(parallel->stats.branch_nodes, serial->stats.branch_nodes) << budget;
  }
}

TEST(MhpSweep, BoxFacesSplitIntoOppositeCorners) {
  std::mt19937_64 rng(1);
  MhpInstance box = BoxFaces(rng);
  const double area = 3.5;
  box.weights.assign(6, area);
  auto s = SolveMhpSweep(box);
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s->feasible);
  EXPECT_NEAR(s->objective, 2 * std::sqrt(3.0) * area, 1e-12);
  for (const MhpSide& side : s->sides) {
    ASSERT_EQ(side.members.size(), 3u);
    // Three mutually orthogonal normals: no opposite pair on one side.
    for (int i : side.members) {
      for (int j : side.members) EXPECT_FALSE(i != j && i / 2 == j / 2);
    }
  }
  EXPECT_GT(s->stats.degenerate_circles, 0);
}

TEST(MhpSweep, FinelySampledSphereGivesHalfTheTotalWeight) {
  std::mt19937_64 rng(99);
  MhpInstance sphere;
  for (int i = 0; i < 1500; ++i) sphere.normals.push_back(RandomUnit(rng));
  auto s = SolveMhpSweep(sphere);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->objective / 1500.0, 0.5, 0.03);
}

TEST(MhpSweep, SingleNormalLeavesTheOtherSideEmpty) {
  MhpInstance in;
  in.normals = {{0, 3, 4}};
  in.weights = {2.0};
  auto s = SolveMhpSweep(in);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->objective, 2.0, 1e-12);
  EXPECT_EQ(s->sides[0].members.size() + s->sides[1].members.size(), 1u);
  EXPECT_TRUE(s->sides[0].members.empty() || s->sides[1].members.empty());
}

TEST(MhpSweep, OpenHemisphereSplitBeatsTheOneSidedSplit) {
  // All in one open hemisphere: (all, empty) is admissible, so E >= |sum|; splitting is better
  // by the triangle inequality unless the normals are parallel.
  MhpInstance in;
  in.normals = {{0, 0, 1}, {0.1, 0, 1}, {0, 0.1, 1}, {-0.1, -0.1, 1}};
  auto s = SolveMhpSweep(in);
  ASSERT_TRUE(s.ok());
  Vec3 sum;
  for (const Vec3& n : in.normals) sum += Normalized(n);
  EXPECT_GT(s->objective, Norm(sum));
  EXPECT_LE(s->objective, 4.0 + 1e-12);
}

TEST(MhpSweep, EmptyInstanceIsFeasibleWithZeroObjective) {
  auto s = SolveMhpSweep({});
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->feasible);
  EXPECT_EQ(s->objective, 0.0);
}

TEST(MhpSweep, DisjointDualsOnEveryCircleAreInfeasible) {
  // Three normals whose duals are tiny caps around three other, mutually far directions: any
  // side holding two of them is empty, and two sides cannot hold three.
  MhpInstance in;
  in.normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const Vec3 centres[3] = {{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  for (const Vec3& c : centres) {
    std::vector<Vec3> hs;
    const Vec3 u = AnyOrthogonal(c), v = Cross(c, u);
    for (int k = 0; k < 4; ++k) {
      const double a = k * kPi / 2;
      hs.push_back(Normalized(c * 0.1 + (u * std::cos(a) + v * std::sin(a)) * -1.0) * -1.0);
    }
    in.duals.push_back(SphericalPolygon::FromHalfspaces(hs));
  }
  auto s = SolveMhpSweep(in);
  auto b = SolveMhpBruteForce(in);
  ASSERT_TRUE(s.ok() && b.ok());
  EXPECT_FALSE(s->feasible);
  EXPECT_FALSE(b->feasible);
  EXPECT_FALSE(s->reason.empty());
}

TEST(MhpSweep, OnCircleNormalsMayTakeANonSeparableAssignment) {
  // Only the circle z = 0 admits a feasible split, and only with {x, -x} beside +z and
  // {y, -y} beside -z: not separable by any line within the circle.
  MhpInstance in;
  in.normals = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  const SphericalPolygon up = testing_util::SquareCap({0, 0, 1}), down = testing_util::SquareCap({0, 0, -1});
  in.duals = {up, down, up, up, down, down};
  auto s = SolveMhpSweep(in);
  auto b = SolveMhpBruteForce(in);
  ASSERT_TRUE(s.ok() && b.ok());
  ASSERT_TRUE(s->feasible);
  ASSERT_TRUE(b->feasible);
  EXPECT_NEAR(s->objective, 2.0, 1e-12);
  EXPECT_NEAR(b->objective, 2.0, 1e-12);
  ExpectWellFormed(in, *s);
}

TEST(MhpValidate, NamesTheFieldAndIndex) {
  MhpInstance in;
  in.normals = {{1, 0, 0}, {0, 0, 0}};
  EXPECT_NE(std::string(ValidateMhpInstance(in).message()).find("normals[1]"), std::string::npos);
  in.normals[1] = {0, 1, 0};
  in.weights = {1.0, -2.0};
  EXPECT_NE(std::string(ValidateMhpInstance(in).message()).find("weights[1]"), std::string::npos);
  in.weights = {1.0};
  EXPECT_NE(std::string(ValidateMhpInstance(in).message()).find("weights"), std::string::npos);
  in.weights = {};
  in.normals[0] = {NAN, 0, 0};
  EXPECT_EQ(SolveMhpSweep(in).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(SolveMhpBruteForce(in).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(MhpSweep, HonoursCancellation) {
  MhpInstance in;
  in.normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  StopToken stop;
  stop.RequestStop();
  EXPECT_EQ(SolveMhpSweep(in, stop).status().code(), absl::StatusCode::kCancelled);
}

// A cancel from another thread while the parallel pivots run ends the sweep with Cancelled (the
// runs poll the token at every pivot); m = 3000 takes far longer than the cancel's delay.
TEST(MhpSweep, HonoursCancellationDuringTheParallelPivots) {
  std::mt19937_64 rng(5);
  MhpInstance in;
  for (int i = 0; i < 3000; ++i) in.normals.push_back(RandomUnit(rng));
  StopToken stop;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop.RequestStop();
  });
  const absl::StatusOr<MhpSolution> s = SolveMhpSweep(in, stop);
  canceller.join();
  EXPECT_EQ(s.status().code(), absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace sp
