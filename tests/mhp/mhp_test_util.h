// Random and degenerate MHP instances for the tests (fixed seeds), and checks of a solution made
// from the instance alone: the objective its directions give, and that no feasible direction
// near a side's beats it.
#ifndef SETUP_PLANNER_TESTS_MHP_MHP_TEST_UTIL_H_
#define SETUP_PLANNER_TESTS_MHP_MHP_TEST_UTIL_H_

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "core/common/angles.h"
#include "core/mhp/mhp.h"
#include "gtest/gtest.h"

namespace sp::testing_util {

inline Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (;;) {
    const Vec3 v{g(rng), g(rng), g(rng)};
    if (Norm(v) > 1e-3) return Normalized(v);
  }
}

// A random convex dual around n: a cap-like polygon of 3..6 half-spaces tilted towards n.
inline SphericalPolygon RandomConvexDual(std::mt19937_64& rng, const Vec3& n) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Vec3> hs;
  const int k = 3 + static_cast<int>(uni(rng) * 4);
  for (int i = 0; i < k; ++i) {
    hs.push_back(Normalized(n * (0.2 + 0.8 * uni(rng)) + RandomUnit(rng) * 0.9));
  }
  return SphericalPolygon::FromHalfspaces(hs);
}

// A square cap of directions around the unit c (half-spaces c - 0.5 u_k for four unit u_k
// perpendicular to c): the caps around +z and -z are disjoint.
inline SphericalPolygon SquareCap(const Vec3& c) {
  std::vector<Vec3> hs;
  const Vec3 u = AnyOrthogonal(c), v = Cross(c, u);
  for (int k = 0; k < 4; ++k) {
    const double a = k * kPi / 2;
    hs.push_back(c + (u * std::cos(a) + v * std::sin(a)) * -0.5);
  }
  return SphericalPolygon::FromHalfspaces(hs);
}

// E of a split computed here from the instance alone: each normal divided by its own length,
// each weight (1 when the instance has none) times the dot product with its side's direction.
// It shares nothing with the solvers (not MhpObjective, nor their merged, normalised instance),
// so a mistake common to both solvers cannot hide in the value they are compared on.
inline double IndependentObjective(const MhpInstance& instance, const std::array<MhpSide, 2>& sides) {
  double e = 0;
  for (const MhpSide& side : sides) {
    for (int i : side.members) {
      const Vec3& n = instance.normals[i];
      const double length = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      const double w = instance.weights.empty() ? 1.0 : instance.weights[i];
      e += w * (side.direction.x * n.x + side.direction.y * n.y + side.direction.z * n.z) / length;
    }
  }
  return e;
}

// The half-spaces (inward normals) of dual i: its own hemisphere when the instance has no duals.
inline std::vector<Vec3> DualHalfspaces(const MhpInstance& instance, int i) {
  if (instance.duals.empty()) return {instance.normals[i]};
  return instance.duals[i].halfspaces();
}

// Checks that no feasible direction near a side's direction does better for that side: the
// side's value N . sum(w_i n_i) over the intersection of its members' duals is linear in N and
// the intersection convex, so a direction that no small feasible move improves is the side's
// optimum. Probes random moves at three scales from each side's direction and, when the
// unconstrained optimum (the normalised weighted sum) is feasible, requires it. Returns the
// number of feasible probes (a check that probed nothing proves nothing).
inline int ExpectSidesLocallyOptimal(const MhpInstance& instance, const std::array<MhpSide, 2>& sides,
                                     std::mt19937_64& rng, double tolerance) {
  int probes = 0;
  for (const MhpSide& side : sides) {
    if (side.members.empty()) continue;
    Vec3 sum;
    std::vector<Vec3> halfspaces;
    for (int i : side.members) {
      const double w = instance.weights.empty() ? 1.0 : instance.weights[i];
      sum += Normalized(instance.normals[i]) * w;
      for (const Vec3& h : DualHalfspaces(instance, i)) halfspaces.push_back(Normalized(h));
    }
    auto feasible = [&](const Vec3& u) {
      for (const Vec3& h : halfspaces) {
        if (Dot(h, u) < 0) return false;
      }
      return true;
    };
    const double value = Dot(side.direction, sum);
    const double scale = tolerance * (1 + Norm(sum));
    if (Norm(sum) > 0 && feasible(Normalized(sum))) {
      ++probes;
      EXPECT_NEAR(value, Norm(sum), scale) << "the weighted sum is feasible but not taken";
    }
    for (double step : {1e-1, 1e-3, 1e-6}) {
      for (int k = 0; k < 20; ++k) {
        const Vec3 u = Normalized(side.direction + RandomUnit(rng) * step);
        if (!feasible(u)) continue;
        ++probes;
        EXPECT_LE(Dot(u, sum), value + scale) << "a feasible move of " << step << " improves the side";
      }
    }
  }
  return probes;
}

}  // namespace sp::testing_util

#endif  // SETUP_PLANNER_TESTS_MHP_MHP_TEST_UTIL_H_
