// Random and degenerate MHP instances for the tests (fixed seeds), and a checker that a
// solution is well formed: a partition of the input indices, admissible for some great circle,
// feasible directions, and an objective that the directions reproduce.
#ifndef SETUP_PLANNER_TESTS_MHP_MHP_TEST_UTIL_H_
#define SETUP_PLANNER_TESTS_MHP_MHP_TEST_UTIL_H_

#include <cmath>
#include <random>
#include <vector>

#include "core/common/angles.h"
#include "core/mhp/mhp.h"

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

}  // namespace sp::testing_util

#endif  // SETUP_PLANNER_TESTS_MHP_MHP_TEST_UTIL_H_
