#include "core/sampling/surface_samples.h"

#include <algorithm>
#include <cmath>
#include <random>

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

// The sampling written as one serial loop (the first construction), for the comparison below.
SurfaceSamples SerialReference(const TriangleMesh& mesh, const std::vector<bool>& valid, int64_t samples,
                               uint64_t seed) {
  std::vector<int32_t> usable;
  std::vector<double> areas;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!valid.empty() && !valid[f]) continue;
    const double area = FaceArea(mesh, static_cast<int32_t>(f));
    if (!(area > 0.0) || !std::isfinite(area)) continue;
    usable.push_back(static_cast<int32_t>(f));
    areas.push_back(area);
  }
  SurfaceSamples out;
  if (samples == 0) {
    for (size_t i = 0; i < usable.size(); ++i) {
      out.points.push_back(FaceCentroid(mesh, usable[i]));
      out.normals.push_back(FaceNormal(mesh, usable[i]));
      out.faces.push_back(usable[i]);
      out.weights.push_back(areas[i]);
    }
    return out;
  }
  std::vector<double> cumulative(usable.size() + 1, 0.0);
  for (size_t i = 0; i < usable.size(); ++i) cumulative[i + 1] = cumulative[i] + areas[i];
  const double total = cumulative.back();
  std::mt19937_64 rng(seed);
  auto unit = [&] { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); };
  struct Draw {
    size_t slot;
    Vec3 point;
  };
  std::vector<Draw> draws;
  for (int64_t s = 0; s < samples; ++s) {
    const double u = unit() * total;
    size_t slot = std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin() - 1;
    slot = std::min(slot, usable.size() - 1);
    const double r1 = std::sqrt(unit());
    const double r2 = unit();
    const Face& t = mesh.faces[usable[slot]];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    draws.push_back({slot, a * (1.0 - r1) + b * (r1 * (1.0 - r2)) + c * (r1 * r2)});
  }
  std::stable_sort(draws.begin(), draws.end(), [](const Draw& x, const Draw& y) { return x.slot < y.slot; });
  for (const Draw& d : draws) {
    out.points.push_back(d.point);
    out.normals.push_back(FaceNormal(mesh, usable[d.slot]));
    out.faces.push_back(usable[d.slot]);
    out.weights.push_back(total / static_cast<double>(samples));
  }
  return out;
}

// The parallel ranges and batches against the serial loop, bit for bit: a random soup of 40,000
// faces with degenerate ones (a repeated index, collinear corners) and a mask, every sample count
// from one face's worth to more than two batches of draws.
TEST(SampleSurface, IsTheSerialLoopBitForBit) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
  TriangleMesh mesh;
  for (int i = 0; i < 20000; ++i) mesh.vertices.push_back({coordinate(rng), coordinate(rng), coordinate(rng)});
  mesh.vertices.push_back({0, 0, 0});
  mesh.vertices.push_back({1, 1, 1});
  mesh.vertices.push_back({2, 2, 2});
  std::vector<bool> valid;
  for (int f = 0; f < 40000; ++f) {
    const int32_t a = static_cast<int32_t>(rng() % 20000), b = static_cast<int32_t>(rng() % 20000),
                  c = static_cast<int32_t>(rng() % 20000);
    if (f % 97 == 0) {
      mesh.faces.push_back({a, a, b});  // repeated index
    } else if (f % 101 == 0) {
      mesh.faces.push_back({20000, 20001, 20002});  // collinear
    } else {
      mesh.faces.push_back({a, b, c});
    }
    valid.push_back(f % 13 != 0);
  }
  for (const std::vector<bool>& mask : {std::vector<bool>{}, valid}) {
    for (int64_t samples : {int64_t{0}, int64_t{1}, int64_t{20000}, int64_t{140000}}) {
      SCOPED_TRACE(::testing::Message() << "samples " << samples << (mask.empty() ? "" : ", masked"));
      SamplingOptions options;
      options.samples = samples;
      options.seed = 5;
      auto got = SampleSurface(mesh, mask, options);
      ASSERT_TRUE(got.ok()) << got.status();
      const SurfaceSamples want = SerialReference(mesh, mask, samples, options.seed);
      ASSERT_EQ(got->size(), want.size());
      EXPECT_TRUE(got->points == want.points);
      EXPECT_TRUE(got->normals == want.normals);
      EXPECT_TRUE(got->faces == want.faces);
      EXPECT_TRUE(got->weights == want.weights);
    }
  }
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
