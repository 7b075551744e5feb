// Condition 1 within the machining tolerance (docs/ACCESSIBILITY.md, "Definition"): a direction
// may slope into the point's own face by at most delta / D. These tests check the oracle's three
// paths (single ray, a stream settled by the tangent-plane test, rays along one direction)
// against the definition computed directly and against the brute-force twin.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/mesh/part_generators.h"
#include "core/sampling/sphere_directions.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/face_access.h"
#include "gtest/gtest.h"
#include "tests/visibility/brute_force_access.h"

namespace sp {
namespace {

using testing::BruteForceAccess;
using testing::Verdict;

// D of the definition, computed here from the vertices directly.
double Diameter(const TriangleMesh& mesh) {
  Vec3 mean{0, 0, 0};
  for (const Vec3& v : mesh.vertices) mean = mean + v;
  mean = mean * (1.0 / static_cast<double>(mesh.vertices.size()));
  double max2 = 0;
  for (const Vec3& v : mesh.vertices) max2 = std::max(max2, SquaredNorm(v - mean));
  return 2.0 * std::sqrt(max2);
}

// A closed box [-5, 5] x [-20, 20] x [-2, 2] whose +X wall is tilted by `tilt` rad about the Y
// axis: tilt > 0 leans its top outwards (the wall overhangs, its normal slopes away from +Z by
// tilt), tilt < 0 drafts it. Faces are oriented outwards; faces 0 and 1 are the tilted wall.
TriangleMesh BoxWithTiltedWall(double tilt) {
  const double lean = 2.0 * std::tan(tilt);  // half the wall's height times the slope
  TriangleMesh m;
  m.vertices = {{-5, -20, -2}, {5 - lean, -20, -2}, {5 - lean, 20, -2}, {-5, 20, -2},
                {-5, -20, 2},  {5 + lean, -20, 2},  {5 + lean, 20, 2},  {-5, 20, 2}};
  m.faces = {{1, 2, 6}, {1, 6, 5},   // +X wall
             {0, 4, 7}, {0, 7, 3},   // -X
             {0, 1, 5}, {0, 5, 4},   // -Y
             {3, 7, 6}, {3, 6, 2},   // +Y
             {0, 3, 2}, {0, 2, 1},   // bottom
             {4, 5, 6}, {4, 6, 7}};  // top
  return m;
}

Vec3 Centroid(const TriangleMesh& m, int f) {
  return (m.vertices[m.faces[f][0]] + m.vertices[m.faces[f][1]] + m.vertices[m.faces[f][2]]) * (1.0 / 3.0);
}

Vec3 Normal(const TriangleMesh& m, int f) {
  const Face& t = m.faces[f];
  return Normalized(Cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
}

// The wall tilted by +-1e-7, +-1e-5 and +-1e-3 rad towards the tool (+Z; an overhang) and away
// from it (a draft), with the tolerance at half and at twice the threshold D sin(tilt). By the
// definition: a draft is accessible; an overhang is accessible iff sin(tilt) <= delta / D (then
// the tool sinks at most the wall's height times sin(tilt) < delta into the wall, so condition 2
// holds too); every path of the oracle and the brute force give exactly that.
TEST(GrazingTolerance, SteppedWallTiltFollowsTheDefinition) {
  const Vec3 up{0, 0, 1};
  int accessible_cases = 0, blocked_cases = 0;
  for (const double magnitude : {1e-7, 1e-5, 1e-3}) {
    for (const double sign : {1.0, -1.0}) {
      const double tilt = sign * magnitude;
      const TriangleMesh box = BoxWithTiltedWall(tilt);
      const double d_part = Diameter(box);
      for (const double factor : {0.5, 2.0}) {
        const double delta = factor * d_part * std::sin(magnitude);
        AccessTolerance tolerance;
        tolerance.relative_to_radius = 0;
        tolerance.relative_to_extent = 0;
        tolerance.absolute = delta;
        const ToolSpec tool{1.0, 0.0, 0.0};
        auto oracle = AccessibilityOracle::Build(box, tool, tolerance);
        ASSERT_TRUE(oracle.ok()) << oracle.status();
        ASSERT_DOUBLE_EQ((*oracle)->tolerance(), delta);
        EXPECT_DOUBLE_EQ((*oracle)->grazing_slope(), delta / d_part);
        const BruteForceAccess reference(box, tool, 0.0, 0.0, 0.0, delta);
        const bool want = tilt < 0 || std::sin(magnitude) <= delta / d_part;
        (want ? accessible_cases : blocked_cases) += 1;
        const std::string label = "tilt " + std::to_string(tilt) + " delta " + std::to_string(factor) + " x threshold";
        std::vector<Vec3> points, normals;
        for (int f = 0; f < 2; ++f) {
          const Vec3 p = Centroid(box, f), n = Normal(box, f);
          // The wall's normal slopes by the tilt: d . n = -sin(tilt).
          EXPECT_NEAR(Dot(n, up), -std::sin(tilt), 1e-15);
          points.push_back(p);
          normals.push_back(n);
          EXPECT_EQ((*oracle)->Accessible(p, n, up), want) << label << " face " << f;
          // Enough directions for the tangent-plane test (the box is convex: the sample settles).
          const std::vector<Vec3> set = {up, n, Normalized(n + up), Normalized(n - up * 0.5)};
          std::vector<uint8_t> out(set.size());
          (*oracle)->AccessibleDirections(p, n, set.data(), static_cast<int64_t>(set.size()), out.data());
          EXPECT_EQ(out[0] != 0, want) << label << " face " << f << " (stream)";
          const Verdict v = reference.Access(p, n, up);
          EXPECT_EQ(v, want ? Verdict::kAccessible : Verdict::kBlocked) << label << " face " << f << " (brute force)";
        }
        auto rows =
            PointAccessibility(**oracle, points, normals, {up, normals[0], up * -1.0, Normalized(up + normals[0])});
        ASSERT_TRUE(rows.ok());
        for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ((*rows)[0][i] != 0, want) << label << " (along)";
      }
    }
  }
  EXPECT_EQ(blocked_cases, 3);  // the overhangs with delta at half the threshold
  EXPECT_EQ(accessible_cases, 9);
}

// Directions in and around the band d . n in [-delta / D, 0) at every face centroid of parts with
// walls, pockets and undercuts, in random tangent orientations: the oracle's stream and single
// ray agree with the brute force (counted near-tangent ties aside), and the band does decide.
TEST(GrazingTolerance, DirectionsAroundTheBandMatchTheBruteForce) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int64_t compared = 0, ties = 0, band_accessible = 0, below_band = 0;
  for (const std::string name : {"box", "pocket_box", "slot", "overhang", "bowl"}) {
    auto part = MakePart(name, {});
    ASSERT_TRUE(part.ok()) << part.status();
    for (const double r : {0.0, 1.5}) {
      const ToolSpec tool{r, 0.0, 0.0};
      auto oracle = AccessibilityOracle::Build(*part, tool);
      ASSERT_TRUE(oracle.ok()) << oracle.status();
      const BruteForceAccess reference(*part, tool);
      ASSERT_DOUBLE_EQ((*oracle)->grazing_slope(), reference.grazing_slope);
      const double slope = reference.grazing_slope;
      for (size_t f = 0; f < part->faces.size(); f += 2) {
        const Vec3 p = Centroid(*part, static_cast<int>(f)), n = Normal(*part, static_cast<int>(f));
        std::vector<Vec3> set;
        for (const double u : {0.0, 0.5, 0.999999, 1.000001, 2.0, -0.5}) {
          const Vec3 t = Normalized(Cross(n, Vec3{unit(rng), unit(rng), unit(rng)}));
          const double s = -u * slope;
          set.push_back(Normalized(t * std::sqrt(1 - s * s) + n * s));
        }
        std::vector<uint8_t> out(set.size());
        (*oracle)->AccessibleDirections(p, n, set.data(), static_cast<int64_t>(set.size()), out.data());
        for (size_t k = 0; k < set.size(); ++k) {
          EXPECT_EQ((*oracle)->Accessible(p, n, set[k]), out[k] != 0);
          const Verdict v = reference.Access(p, n, set[k]);
          ++compared;
          if (v == Verdict::kTie) {
            ++ties;
            continue;
          }
          EXPECT_EQ(out[k] != 0, v == Verdict::kAccessible) << name << " r " << r << " face " << f << " u " << k;
          const double s = Dot(set[k], n);
          if (s < 0 && s >= -slope) band_accessible += out[k];
          if (s < -slope) below_band += 1 - out[k];
        }
      }
    }
  }
  EXPECT_LE(ties, compared / 50);
  EXPECT_GT(band_accessible, compared / 20);  // grazing directions are accepted ...
  EXPECT_GT(below_band, compared / 20);       // ... and directions past the band refused
}

// The rotation of Tang & Liu's examples is the file's business, not the part's: a part turned by
// a general rotation and rounded to float answers, at each face, what the unturned part answers
// for the turned directions. Walls that were exactly parallel to an axis direction now slope by
// about 1e-7 either way, within the tolerance.
TEST(GrazingTolerance, ATurnedFloatPartAnswersAsTheUnturnedOne) {
  const double angle = 0.7;
  const Vec3 axis = Normalized({1, 2, 3});
  auto turn = [&](const Vec3& v) {  // Rodrigues' rotation
    return v * std::cos(angle) + Cross(axis, v) * std::sin(angle) + axis * (Dot(axis, v) * (1 - std::cos(angle)));
  };
  for (const std::string name : {"pocket_box", "slot", "overhang"}) {
    auto part = MakePart(name, {});
    ASSERT_TRUE(part.ok());
    TriangleMesh turned = *part;
    for (Vec3& v : turned.vertices) {
      const Vec3 w = turn(v);
      v = {static_cast<float>(w.x), static_cast<float>(w.y), static_cast<float>(w.z)};
    }
    std::vector<Vec3> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    std::vector<Vec3> turned_dirs;
    for (const Vec3& d : dirs) turned_dirs.push_back(turn(d));
    for (const double r : {0.0, 1.0}) {
      auto a = AccessibilityOracle::Build(*part, {r, 0.0, 0.0});
      auto b = AccessibilityOracle::Build(turned, {r, 0.0, 0.0});
      ASSERT_TRUE(a.ok() && b.ok());
      auto rows_a = FaceAccessibility(**a, *part, dirs);
      auto rows_b = FaceAccessibility(**b, turned, turned_dirs);
      ASSERT_TRUE(rows_a.ok() && rows_b.ok());
      int64_t reached = 0, differ = 0;
      for (size_t k = 0; k < dirs.size(); ++k) {
        for (size_t f = 0; f < part->faces.size(); ++f) {
          reached += (*rows_a)[k][f];
          differ += (*rows_a)[k][f] != (*rows_b)[k][f];
        }
      }
      EXPECT_EQ(differ, 0) << name << " r " << r;
      EXPECT_GT(reached, 0);
    }
  }
}

}  // namespace
}  // namespace sp
