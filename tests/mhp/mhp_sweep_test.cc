// Property and degenerate-family tests of SolveMhpSweep against SolveMhpBruteForce.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/mhp/mhp.h"
#include "core/spherical/exact_predicates.h"
#include "gtest/gtest.h"
#include "tests/mhp/mhp_test_util.h"

namespace sp {
namespace {

using testing_util::RandomConvexDual;
using testing_util::RandomUnit;

// Checks the solution's own consistency against the instance (not against another solver).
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
      const SphericalPolygon dual = instance.duals.empty()
                                        ? SphericalPolygon::Hemisphere(instance.normals[i])
                                        : instance.duals[i];
      for (const Vec3& h : dual.halfspaces()) {
        EXPECT_GE(Dot(Normalized(h), side.direction), -1e-9) << "member " << i;
      }
    }
  }
  EXPECT_NEAR(MhpObjective(instance, s.sides), s.objective, 1e-9 * (1 + std::fabs(s.objective)));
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
    EXPECT_NEAR(sweep->objective, brute->objective, 1e-9 * (1 + std::fabs(brute->objective)))
        << label;
  }
}

TEST(MhpSweep, MatchesBruteForceOnRandomHemisphereDuals) {
  std::mt19937_64 rng(20050101);
  for (int trial = 0; trial < 1500; ++trial) {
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

}  // namespace
}  // namespace sp
