// AssignFaces with a row cache gives the same answer as without one and only traces the
// directions it has not seen.
#include "core/plan/face_assignment.h"

#include "core/mesh/mesh_report.h"
#include "core/mesh/part_generators.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

TEST(AssignFaces, RowCacheReusesUnchangedDirectionsAndChangesNothing) {
  auto part = MakePart("pocket_box", {.resolution = 2});
  ASSERT_TRUE(part.ok());
  ToolSpec tool;
  tool.radius = 1.5;
  auto oracle = AccessibilityOracle::Build(*part, tool);
  ASSERT_TRUE(oracle.ok()) << oracle.status();
  const FaceFrame faces = MakeFaceFrame(*part, std::vector<bool>(part->faces.size(), true));
  const Vec3 a = Normalized(Vec3{0, 0, 1}), b = Normalized(Vec3{1, 0.2, -0.3}), c = Normalized(Vec3{-0.4, 1, 0.1});

  FaceRowCache cache;
  auto first = AssignFaces(faces, **oracle, {a, b}, {}, &cache);
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(cache.directions.size(), 2u);
  auto moved = AssignFaces(faces, **oracle, {a, c}, {}, &cache);  // b replaced by c
  ASSERT_TRUE(moved.ok());
  auto fresh = AssignFaces(faces, **oracle, {a, c}, {});
  ASSERT_TRUE(fresh.ok());
  EXPECT_EQ(moved->face_setup, fresh->face_setup);
  EXPECT_EQ(moved->served_quality, fresh->served_quality);
  EXPECT_EQ(moved->assigned_area, fresh->assigned_area);
  EXPECT_GT(moved->rays, 0);
  EXPECT_LT(moved->rays, fresh->rays);  // only c was traced
  EXPECT_EQ(cache.directions.size(), 3u);
  auto again = AssignFaces(faces, **oracle, {c, a}, {}, &cache);  // order swapped, all cached
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->rays, 0);
  for (size_t f = 0; f < faces.valid.size(); ++f) {
    const int32_t want = fresh->face_setup[f] < 0 ? fresh->face_setup[f] : 1 - fresh->face_setup[f];
    // Swapping the order swaps the indices, except on exact ties, which go to the lower index.
    if (Dot(a, faces.normals[f]) != Dot(c, faces.normals[f])) {
      EXPECT_EQ(again->face_setup[f], want) << f;
    }
  }
}

}  // namespace
}  // namespace sp
