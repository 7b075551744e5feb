#include "core/sampling/surface_samples.h"

#include <cmath>

#include "core/mesh/part_generators.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

TriangleMesh TwoTrianglesAndADegenerateOne() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 0, 0}};
  mesh.faces = {{0, 1, 2}, {0, 4, 1}, {0, 3, 1}};  // face 1 is degenerate (collinear)
  return mesh;
}

TEST(SampleSurface, DefaultIsOneCentroidPerValidNonDegenerateFace) {
  const TriangleMesh mesh = TwoTrianglesAndADegenerateOne();
  auto samples = SampleSurface(mesh, {});
  ASSERT_TRUE(samples.ok()) << samples.status();
  ASSERT_EQ(samples->size(), 2);
  EXPECT_EQ(samples->faces[0], 0);
  EXPECT_EQ(samples->faces[1], 2);
  EXPECT_NEAR(samples->points[0].x, 2.0 / 3, 1e-15);
  EXPECT_NEAR(samples->points[0].y, 2.0 / 3, 1e-15);
  EXPECT_EQ(samples->normals[0], Vec3(0, 0, 1));
  EXPECT_NEAR(samples->normals[1].y, 1.0, 1e-15);  // (0,0,3) x (2,0,0)
  EXPECT_NEAR(samples->weights[0], 2.0, 1e-12);
  EXPECT_NEAR(samples->weights[1], 3.0, 1e-12);
}

TEST(SampleSurface, ValidFacesMaskSkipsFaces) {
  const TriangleMesh mesh = TwoTrianglesAndADegenerateOne();
  auto samples = SampleSurface(mesh, {false, true, true});
  ASSERT_TRUE(samples.ok());
  ASSERT_EQ(samples->size(), 1);
  EXPECT_EQ(samples->faces[0], 2);
}

TEST(SampleSurface, WrongMaskLengthAndBadIndicesAreInvalidArgument) {
  const TriangleMesh mesh = TwoTrianglesAndADegenerateOne();
  auto wrong = SampleSurface(mesh, {true});
  EXPECT_EQ(wrong.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(wrong.status().message()).find("valid_faces"), std::string::npos);
  TriangleMesh bad = mesh;
  bad.faces.push_back({0, 1, 9});
  auto out = SampleSurface(bad, {});
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(out.status().message()).find("face 3"), std::string::npos);
  SamplingOptions negative;
  negative.samples = -1;
  EXPECT_EQ(SampleSurface(mesh, {}, negative).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(SampleSurface, WeightedSamplesLieOnTheirFaceFollowAreaAndRepeatForASeed) {
  auto box = MakePart("pocket_box", {});
  ASSERT_TRUE(box.ok());
  SamplingOptions options;
  options.samples = 20000;
  options.seed = 7;
  auto a = SampleSurface(*box, {}, options);
  auto b = SampleSurface(*box, {}, options);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), 20000);
  double total_area = 0;
  for (size_t f = 0; f < box->faces.size(); ++f) total_area += FaceArea(*box, f);
  std::vector<double> per_face(box->faces.size(), 0.0);
  for (int64_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ(a->points[i], b->points[i]);
    const int32_t f = a->faces[i];
    if (i > 0) {
      EXPECT_LE(a->faces[i - 1], f);  // ordered by face
    }
    // On the face's plane and inside its triangle (barycentric test).
    const Face& t = box->faces[f];
    const Vec3 A = box->vertices[t[0]], B = box->vertices[t[1]], C = box->vertices[t[2]];
    const Vec3 n = FaceNormal(*box, f);
    EXPECT_NEAR(Dot(a->points[i] - A, n), 0.0, 1e-9);
    const double area = FaceArea(*box, f);
    const double wa = 0.5 * Dot(Cross(B - a->points[i], C - a->points[i]), n) / area;
    const double wb = 0.5 * Dot(Cross(C - a->points[i], A - a->points[i]), n) / area;
    EXPECT_GE(wa, -1e-9);
    EXPECT_GE(wb, -1e-9);
    EXPECT_LE(wa + wb, 1.0 + 1e-9);
    EXPECT_EQ(a->normals[i], n);
    EXPECT_NEAR(a->weights[i], total_area / 20000, 1e-9);
    per_face[f] += 1;
  }
  // Area-proportional: the pocket floor (z = 15) holds 600 of 12600 area units.
  double floor_count = 0;
  for (size_t f = 0; f < box->faces.size(); ++f) {
    if (FaceNormal(*box, f).z > 0.5 && FaceCentroid(*box, f).z < 20) floor_count += per_face[f];
  }
  const double expected = 20000.0 * 600.0 / total_area;
  EXPECT_NEAR(floor_count, expected, 5 * std::sqrt(expected));
  options.seed = 8;
  auto c = SampleSurface(*box, {}, options);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(c->points[0], a->points[0]);
}

TEST(SampleSurface, StopTokenCancelsWeightedSampling) {
  auto box = MakePart("box", {});
  ASSERT_TRUE(box.ok());
  SamplingOptions options;
  options.samples = 100000;
  StopToken stop;
  stop.RequestStop();
  EXPECT_EQ(SampleSurface(*box, {}, options, stop).status().code(), absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace sp
