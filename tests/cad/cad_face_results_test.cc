// Per-B-rep-face results from per-triangle setups, against hand-computed tables.
#include "core/cad/cad_face_results.h"

#include "core/cad/cad_part.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

// Four unit right triangles (area 0.5 each) in the plane z = 0.
TriangleMesh FourTriangles() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  m.faces = {{0, 1, 2}, {1, 3, 2}, {1, 4, 3}, {4, 5, 3}};
  return m;
}

TEST(CadFaceResults, WholeSplitUnassignedAndEmptyFaces) {
  const TriangleMesh mesh = FourTriangles();
  // Face 0: triangles 0, 1 in setup 1 -> whole. Face 1: triangle 2 in setup 0, triangle 3
  // unassigned. Face 2: no triangle.
  auto r = CadFaceResults(mesh, {1, 1, 0, -1}, 2, {0, 0, 1, 1}, 3);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].setup, 1);
  EXPECT_FALSE((*r)[0].split);
  EXPECT_DOUBLE_EQ((*r)[0].area, 1.0);
  EXPECT_EQ((*r)[0].triangles, 2);
  EXPECT_EQ((*r)[0].area_per_setup, (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ((*r)[1].setup, 0);
  EXPECT_FALSE((*r)[1].split);
  EXPECT_DOUBLE_EQ((*r)[1].unassigned_area, 0.5);
  EXPECT_EQ((*r)[2].setup, -1);
  EXPECT_EQ((*r)[2].triangles, 0);
  EXPECT_EQ(CadFaceName((*r)[2].face), "Face3");
}

TEST(CadFaceResults, SplitFaceReportsAreaPerSetupAndTheLargestShare) {
  TriangleMesh mesh = FourTriangles();
  mesh.vertices[5] = {4, 1, 0};  // triangle 3 grows to area 1.5
  auto r = CadFaceResults(mesh, {0, 0, 2, 1}, 3, {0, 0, 0, 0}, 1);
  ASSERT_TRUE(r.ok());
  const CadFaceResult& f = (*r)[0];
  EXPECT_TRUE(f.split);
  EXPECT_EQ(f.setup, 1);  // 1.5 > 1.0 (setup 0) > 0.5 (setup 2)
  EXPECT_DOUBLE_EQ(f.area_per_setup[0], 1.0);
  EXPECT_DOUBLE_EQ(f.area_per_setup[1], 1.5);
  EXPECT_DOUBLE_EQ(f.area_per_setup[2], 0.5);
  EXPECT_DOUBLE_EQ(f.area, 3.0);
}

TEST(CadFaceResults, TieGoesToTheLowerSetupAndInvalidTrianglesCountButAreNotAssigned) {
  const TriangleMesh mesh = FourTriangles();
  auto r = CadFaceResults(mesh, {1, 0, -2, -2}, 2, {0, 0, 0, 0}, 1);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ((*r)[0].setup, 0);
  EXPECT_TRUE((*r)[0].split);
  EXPECT_EQ((*r)[0].triangles, 4);
  EXPECT_DOUBLE_EQ((*r)[0].unassigned_area, 0.0);
}

TEST(CadFaceResults, MismatchedInputsAreRejected) {
  const TriangleMesh mesh = FourTriangles();
  EXPECT_FALSE(CadFaceResults(mesh, {0, 0, 0}, 1, {0, 0, 0, 0}, 1).ok());
  EXPECT_FALSE(CadFaceResults(mesh, {0, 0, 0, 0}, 1, {0, 0, 0, 1}, 1).ok());
  EXPECT_FALSE(CadFaceResults(mesh, {0, 0, 0, 3}, 2, {0, 0, 0, 0}, 1).ok());
}

}  // namespace
}  // namespace sp
