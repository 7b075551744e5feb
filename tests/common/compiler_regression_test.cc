// Guards against the GCC 12.2 SLP-vectoriser miscompile described in cmake/SetupPlanner.cmake.
#include <vector>

#include "core/common/vec3.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

// noinline keeps the loop a separate function, as in the reproducer.
__attribute__((noinline)) void RoundToFloat(std::vector<Vec3>& points) {
  for (Vec3& v : points) {
    v = {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
  }
}

TEST(CompilerRegression, DoubleToFloatRoundTripOfTriplesIsNotDropped) {
  std::vector<Vec3> points;
  for (int i = 0; i < 16; ++i) points.push_back({1.1 * i + 0.123456789, 2.2 * i + 1e-9, 3.3 + i});
  RoundToFloat(points);
  for (const Vec3& v : points) {
    EXPECT_EQ(v.x, static_cast<double>(static_cast<float>(v.x)));
    EXPECT_EQ(v.y, static_cast<double>(static_cast<float>(v.y)));
    EXPECT_EQ(v.z, static_cast<double>(static_cast<float>(v.z)));
  }
  EXPECT_NE(points[3].x, 1.1 * 3 + 0.123456789);
}

}  // namespace
}  // namespace sp
