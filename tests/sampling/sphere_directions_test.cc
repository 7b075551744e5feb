#include "core/sampling/sphere_directions.h"

#include <cmath>

#include "core/common/angles.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

TEST(SphereDirections, UnitVectorsWithZeroMeanAndEqualAreaBands) {
  for (int count : {1, 2, 7, 64, 1000}) {
    const auto dirs = SphereDirections(count);
    ASSERT_EQ(static_cast<int>(dirs.size()), count);
    Vec3 sum;
    for (const Vec3& d : dirs) {
      EXPECT_NEAR(Norm(d), 1.0, 1e-12);
      sum += d;
    }
    if (count >= 64) {
      EXPECT_LT(Norm(sum) / count, 0.02);
    }
  }
  // Equal-area: each of 10 z-bands holds a tenth of the points (Archimedes).
  const auto dirs = SphereDirections(1000);
  int bands[10] = {};
  for (const Vec3& d : dirs) bands[std::min(9, static_cast<int>((d.z + 1.0) * 5.0))]++;
  for (int b : bands) EXPECT_EQ(b, 100);
  EXPECT_TRUE(SphereDirections(0).empty());
  EXPECT_TRUE(SphereDirections(-3).empty());
}

TEST(SphereDirections, CoveringRadiusShrinksLikeOneOverSqrtD) {
  // Every direction of a finer probe set is within ~1.2 sqrt(4 pi / D) of the lattice.
  const auto probes = SphereDirections(5000);
  for (int count : {100, 400}) {
    const auto dirs = SphereDirections(count);
    double worst = 0;
    for (const Vec3& p : probes) {
      double best = -1;
      for (const Vec3& d : dirs) best = std::max(best, Dot(p, d));
      worst = std::max(worst, std::acos(std::min(1.0, best)));
    }
    EXPECT_LT(worst, 1.2 * std::sqrt(4 * kPi / count)) << count;
  }
}

TEST(NearestDirections, NeighboursAreTheClosestOthersInOrder) {
  const auto dirs = SphereDirections(200);
  const auto nn = NearestDirections(dirs, 6);
  ASSERT_EQ(nn.size(), 200u);
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(nn[i].size(), 6u);
    for (int k = 0; k < 6; ++k) EXPECT_NE(nn[i][k], i);
    for (int k = 0; k + 1 < 6; ++k) {
      EXPECT_GE(Dot(dirs[i], dirs[nn[i][k]]), Dot(dirs[i], dirs[nn[i][k + 1]]));
    }
    // No other point is closer than the sixth neighbour.
    int closer = 0;
    for (int j = 0; j < 200; ++j) {
      if (j != i && Dot(dirs[i], dirs[j]) > Dot(dirs[i], dirs[nn[i][5]])) ++closer;
    }
    EXPECT_LE(closer, 5);
  }
}

}  // namespace
}  // namespace sp
