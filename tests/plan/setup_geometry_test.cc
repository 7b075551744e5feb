#include "core/plan/setup_geometry.h"

#include <cmath>
#include <random>

#include "core/mesh/part_generators.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

TEST(RotationToPlusZ, MapsRandomAndDegenerateDirectionsOntoZ) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  std::vector<Vec3> dirs = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, {1e-17, 0, -1}};
  for (int i = 0; i < 200; ++i) dirs.push_back(Normalized(Vec3{g(rng), g(rng), g(rng)}));
  for (const Vec3& raw : dirs) {
    const Vec3 d = Normalized(raw);
    const auto r = RotationToPlusZ(d);
    const Vec3 z = Rotate(r, d);
    EXPECT_NEAR(z.x, 0, 1e-12);
    EXPECT_NEAR(z.y, 0, 1e-12);
    EXPECT_NEAR(z.z, 1, 1e-12);
    // Orthonormal with determinant +1.
    const Vec3 c0{r[0], r[3], r[6]}, c1{r[1], r[4], r[7]}, c2{r[2], r[5], r[8]};
    EXPECT_NEAR(Dot(c0, c1), 0, 1e-12);
    EXPECT_NEAR(Dot(c0, c2), 0, 1e-12);
    EXPECT_NEAR(Norm(c0), 1, 1e-12);
    EXPECT_NEAR(Dot(Cross(c0, c1), c2), 1, 1e-12);
    // The quaternion rotates d onto Z as well: v' = v + 2w (q x v) + 2 q x (q x v).
    const auto q = QuaternionFromRotation(r);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1, 1e-12);
    const Vec3 qv{q[1], q[2], q[3]};
    const Vec3 t = Cross(qv, d) * 2.0;
    const Vec3 rotated = d + t * q[0] + Cross(qv, t);
    EXPECT_NEAR(rotated.z, 1, 1e-9);
  }
}

TEST(SetupPatches, SplitsFacesIntoEdgeConnectedComponents) {
  auto box = MakePart("box", {.resolution = 1});
  ASSERT_TRUE(box.ok());
  std::vector<int32_t> setup(box->faces.size(), 1);
  std::vector<double> area(box->faces.size());
  int top_faces = 0;
  for (int32_t f = 0; f < static_cast<int32_t>(box->faces.size()); ++f) {
    area[f] = FaceArea(*box, f);
    const Vec3 n = FaceNormal(*box, f);
    if (std::abs(n.z) > 0.5) {  // top and bottom: two separate patches
      setup[f] = 0;
      ++top_faces;
    }
  }
  const auto patches = SetupPatches(*box, area, setup, 0);
  ASSERT_EQ(patches.size(), 2u);
  EXPECT_EQ(patches[0].face_count + patches[1].face_count, top_faces);
  EXPECT_NEAR(patches[0].area, 1200, 1e-9);
  const auto sides = SetupPatches(*box, area, setup, 1);
  ASSERT_EQ(sides.size(), 1u);  // the four walls form a ring
  EXPECT_NEAR(sides[0].area, 2 * (600 + 800), 1e-9);
}

TEST(ScallopHeight, MatchesTheFormulaAndSaturates) {
  const double r = 3, s = 1;
  EXPECT_NEAR(ScallopHeight(r, s, 1.0), r - std::sqrt(r * r - 0.25), 1e-15);
  const double c = std::cos(0.7);
  EXPECT_NEAR(ScallopHeight(r, s, c), r - std::sqrt(r * r - std::pow(s / (2 * c), 2)), 1e-15);
  EXPECT_GT(ScallopHeight(r, s, c), ScallopHeight(r, s, 1.0));  // grows with the angle
  EXPECT_EQ(ScallopHeight(r, 10, 1.0), r);
  EXPECT_EQ(ScallopHeight(r, s, 0.0), r);
  EXPECT_EQ(ScallopHeight(r, 0, 0.5), 0.0);
}

}  // namespace
}  // namespace sp
