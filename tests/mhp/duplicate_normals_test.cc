// MergeDuplicateNormals: same-direction normals merged heaviest first, duals intersected, and a
// normal whose dual would empty the merged dual set aside.
#include "core/mhp/duplicate_normals.h"

#include "gtest/gtest.h"

namespace sp {
namespace {

TEST(DuplicateNormals, SameDirectionsMergeAndConflictingDualsAreSetAside) {
  const Vec3 z{0, 0, 1};
  // Items 0, 2 and 3 point along +Z (item 3 scaled); item 1 along +X.
  const std::vector<Vec3> normals = {z, {1, 0, 0}, z, 2.0 * z};
  const std::vector<double> weights = {1.0, 5.0, 3.0, 2.0};
  // Item 2 (heaviest +Z) allows x >= 0 on z >= 0; item 3 adds y >= 0 (compatible); item 0's dual
  // (x <= -z/2, y <= -z/2) is not empty but meets that intersection nowhere.
  const std::vector<SphericalPolygon> duals = {
      SphericalPolygon::FromHalfspaces({{-1, 0, -0.5}, {0, -1, -0.5}}),
      SphericalPolygon::Hemisphere({1, 0, 0}),
      SphericalPolygon::FromHalfspaces({z, {1, 0, 0}}),
      SphericalPolygon::FromHalfspaces({z, {0, 1, 0}}),
  };
  const MergedNormals merged = MergeDuplicateNormals(normals, weights, duals);
  ASSERT_EQ(merged.instance.normals.size(), 2u);
  // Heaviest first: +X (weight 5) is entry 0, the +Z group entry 1.
  EXPECT_EQ(merged.entry[1], 0);
  EXPECT_EQ(merged.entry[2], 1);
  EXPECT_EQ(merged.entry[3], 1);
  EXPECT_EQ(merged.entry[0], -1);
  EXPECT_DOUBLE_EQ(merged.instance.weights[1], 5.0);
  // The merged dual is the intersection of items 2 and 3: x >= 0 and y >= 0 on z >= 0.
  const SphericalPolygon& d = merged.instance.duals[1];
  EXPECT_TRUE(d.Contains(Normalized(Vec3{1, 1, 1})));
  EXPECT_FALSE(d.Contains(Normalized(Vec3{-1, 1, 1})));
  EXPECT_FALSE(d.Contains(Normalized(Vec3{1, -1, 1})));
}

TEST(DuplicateNormals, DistinctDirectionsPassThroughInWeightOrder) {
  const std::vector<Vec3> normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<double> weights = {1.0, 3.0, 2.0};
  std::vector<SphericalPolygon> duals;
  for (const Vec3& n : normals) duals.push_back(SphericalPolygon::Hemisphere(n));
  const MergedNormals merged = MergeDuplicateNormals(normals, weights, duals);
  EXPECT_EQ(merged.entry, (std::vector<int32_t>{2, 0, 1}));
  EXPECT_EQ(merged.instance.weights, (std::vector<double>{3.0, 2.0, 1.0}));
}

}  // namespace
}  // namespace sp
