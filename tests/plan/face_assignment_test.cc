// AssignFaces with a row cache gives the same answer as without one and only traces the
// directions it has not seen.
#include "core/plan/face_assignment.h"

#include <algorithm>

#include "core/mesh/mesh_report.h"
#include "core/mesh/part_generators.h"
#include "core/plan/setup_plan.h"
#include "core/visibility/face_access.h"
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

// The assignment against its definition computed face by face from the exact rows:
// the best-aligned reaching direction (ties to the lower index), and the sums in face order.
TEST(AssignFaces, IsTheSerialDefinitionOverTheExactRows) {
  auto part = MakePart("pocket_box", {.resolution = 3});
  ASSERT_TRUE(part.ok());
  ToolSpec tool;
  tool.radius = 1.0;
  auto oracle = AccessibilityOracle::Build(*part, tool);
  ASSERT_TRUE(oracle.ok()) << oracle.status();
  std::vector<bool> valid(part->faces.size(), true);
  for (size_t f = 0; f < valid.size(); f += 7) valid[f] = false;  // some invalid faces
  const FaceFrame faces = MakeFaceFrame(*part, valid);
  // +z twice (an exact tie), a tilted direction and -x.
  const std::vector<Vec3> dirs = {{0, 0, 1}, Normalized(Vec3{0.3, -0.2, 1}), {0, 0, 1}, {-1, 0, 0}};
  auto got = AssignFaces(faces, **oracle, dirs, {});
  ASSERT_TRUE(got.ok());
  auto rows = PointAccessibility(**oracle, faces.centroids, faces.normals, dirs);
  ASSERT_TRUE(rows.ok());
  std::vector<int32_t> want(valid.size(), kUnassignedFace);
  double area = 0.0, quality = 0.0;
  int64_t assigned = 0;
  for (size_t f = 0; f < valid.size(); ++f) {
    if (!valid[f]) {
      want[f] = kInvalidFace;
      continue;
    }
    double best = -1.0;
    for (size_t k = 0; k < dirs.size(); ++k) {
      const double a = Dot(dirs[k], faces.normals[f]);
      if ((*rows)[k][f] && a > best) {
        best = a;
        want[f] = static_cast<int32_t>(k);
      }
    }
    if (want[f] < 0) continue;
    ++assigned;
    area += faces.areas[f];
    quality += faces.areas[f] * best;
  }
  EXPECT_EQ(got->face_setup, want);
  EXPECT_EQ(got->assigned_area, area);  // bitwise: the same sums in the same order
  EXPECT_EQ(got->served_quality, quality);
  EXPECT_GT(assigned, static_cast<int64_t>(valid.size() / 3));
  EXPECT_EQ(std::count(want.begin(), want.end(), 2), 0);  // the tie went to setup 0
}

}  // namespace
}  // namespace sp
