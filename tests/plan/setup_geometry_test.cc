#include "core/plan/setup_geometry.h"

#include <algorithm>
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
  const auto all = SetupPatches(*box, area, setup, 2);
  ASSERT_EQ(all.size(), 2u);
  const auto& patches = all[0];
  ASSERT_EQ(patches.size(), 2u);
  EXPECT_EQ(patches[0].face_count + patches[1].face_count, top_faces);
  EXPECT_NEAR(patches[0].area, 1200, 1e-9);
  const auto& sides = all[1];
  ASSERT_EQ(sides.size(), 1u);  // the four walls form a ring
  EXPECT_NEAR(sides[0].area, 2 * (600 + 800), 1e-9);
}

// Reference: breadth-first search over faces sharing an undirected edge, per setup.
std::vector<std::vector<std::vector<int32_t>>> ReferencePatches(const TriangleMesh& mesh,
                                                                const std::vector<int32_t>& setup, int k) {
  const int32_t nf = static_cast<int32_t>(mesh.faces.size());
  auto shares_edge = [&](int32_t f, int32_t g) {
    int common = 0;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) common += mesh.faces[f][a] == mesh.faces[g][b];
    }
    return common >= 2;
  };
  std::vector<std::vector<std::vector<int32_t>>> out(k);
  std::vector<bool> seen(nf, false);
  for (int32_t f = 0; f < nf; ++f) {
    if (seen[f] || setup[f] < 0 || setup[f] >= k) continue;
    std::vector<int32_t> component = {f};
    seen[f] = true;
    for (size_t i = 0; i < component.size(); ++i) {
      for (int32_t g = 0; g < nf; ++g) {
        if (!seen[g] && setup[g] == setup[f] && shares_edge(component[i], g)) {
          seen[g] = true;
          component.push_back(g);
        }
      }
    }
    std::sort(component.begin(), component.end());
    out[setup[f]].push_back(component);
  }
  return out;
}

TEST(SetupPatches, MatchesABreadthFirstReferenceOnRandomAssignments) {
  auto sphere = MakePart("sphere", {.resolution = 2});
  ASSERT_TRUE(sphere.ok());
  const int32_t nf = static_cast<int32_t>(sphere->faces.size());
  std::vector<double> area(nf);
  for (int32_t f = 0; f < nf; ++f) area[f] = FaceArea(*sphere, f);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int k = 1 + trial % 4;
    std::uniform_int_distribution<int> pick(-2, k - 1);  // -2, -1: invalid and unassigned faces
    std::vector<int32_t> setup(nf);
    for (auto& s : setup) s = pick(rng);
    const auto got = SetupPatches(*sphere, area, setup, k);
    const auto want = ReferencePatches(*sphere, setup, k);
    ASSERT_EQ(got.size(), static_cast<size_t>(k));
    for (int s = 0; s < k; ++s) {
      std::vector<std::vector<int32_t>> got_faces;
      double previous = INFINITY;
      for (const Patch& p : got[s]) {
        EXPECT_LE(p.area, previous);  // largest first
        previous = p.area;
        EXPECT_EQ(p.face_count, static_cast<int64_t>(p.faces.size()));
        EXPECT_TRUE(std::is_sorted(p.faces.begin(), p.faces.end()));
        got_faces.push_back(p.faces);
      }
      auto want_faces = want[s];
      std::sort(got_faces.begin(), got_faces.end());
      std::sort(want_faces.begin(), want_faces.end());
      EXPECT_EQ(got_faces, want_faces) << "trial " << trial << " setup " << s;
    }
  }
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
