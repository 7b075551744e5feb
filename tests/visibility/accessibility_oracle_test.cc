#include "core/visibility/accessibility_oracle.h"

#include <algorithm>
#include <limits>
#include <random>
#include <string>

#include "core/mesh/part_generators.h"
#include "core/sampling/sphere_directions.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/face_access.h"
#include "gtest/gtest.h"
#include "tests/visibility/brute_force_access.h"

namespace sp {
namespace {

using testing::BruteForceAccess;
using testing::Verdict;

std::unique_ptr<AccessibilityOracle> MustBuild(const TriangleMesh& mesh, const ToolSpec& tool) {
  auto oracle = AccessibilityOracle::Build(mesh, tool);
  EXPECT_TRUE(oracle.ok()) << oracle.status();
  return oracle.ok() ? std::move(*oracle) : nullptr;
}

// A uniformly distributed point of face f (barycentric coordinates folded into the triangle).
Vec3 RandomPointOnFace(const TriangleMesh& mesh, int32_t f, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> bary(0.0, 1.0);
  const Face& t = mesh.faces[f];
  double u = bary(rng), v = bary(rng);
  if (u + v > 1) u = 1 - u, v = 1 - v;
  return mesh.vertices[t[0]] * (1 - u - v) + mesh.vertices[t[1]] * u + mesh.vertices[t[2]] * v;
}

TriangleMesh Part(const std::string& name, int resolution = 1, double slot_width = 4.0) {
  PartOptions options;
  options.resolution = resolution;
  options.slot_width = slot_width;
  auto mesh = MakePart(name, options);
  EXPECT_TRUE(mesh.ok()) << mesh.status();
  return *mesh;
}

struct Agreement {
  int64_t compared = 0;
  int64_t ties = 0;
  int64_t accessible = 0;
  int64_t mismatches = 0;
  std::string first_mismatch;
};

// Compares the oracle with the brute-force reference on face-centroid samples of `mesh`
// (every `stride`-th) over `directions`.
Agreement Compare(const TriangleMesh& mesh, const ToolSpec& tool, const std::vector<Vec3>& directions, int stride = 1) {
  Agreement out;
  auto oracle = MustBuild(mesh, tool);
  if (oracle == nullptr) return out;
  const BruteForceAccess reference(mesh, tool);
  EXPECT_DOUBLE_EQ(oracle->tolerance(), reference.delta);
  auto samples = SampleSurface(mesh, {});
  EXPECT_TRUE(samples.ok());
  std::vector<uint8_t> fast(directions.size());
  for (int64_t s = 0; s < samples->size(); s += stride) {
    const Vec3 p = samples->points[s], n = samples->normals[s];
    oracle->AccessibleDirections(p, n, directions.data(), directions.size(), fast.data());
    for (size_t k = 0; k < directions.size(); ++k) {
      // The single-ray entry point must agree with the stream.
      if (k % 7 == 0) {
        EXPECT_EQ(oracle->Accessible(p, n, directions[k]), fast[k] != 0);
      }
      const Verdict v = reference.Access(p, n, directions[k]);
      ++out.compared;
      if (v == Verdict::kTie) {
        ++out.ties;
        continue;
      }
      const bool want = v == Verdict::kAccessible;
      out.accessible += want;
      if (want != (fast[k] != 0)) {
        if (out.mismatches++ == 0) {
          out.first_mismatch = "face " + std::to_string(samples->faces[s]) + " direction (" +
                               std::to_string(directions[k].x) + ", " + std::to_string(directions[k].y) + ", " +
                               std::to_string(directions[k].z) + ") reference " + (want ? "accessible" : "blocked");
        }
      }
    }
  }
  return out;
}

struct CompareCase {
  std::string part;
  int resolution;
  double slot_width;
  ToolSpec tool;
  int stride;
};

class OracleMatchesBruteForce : public ::testing::TestWithParam<CompareCase> {};

TEST_P(OracleMatchesBruteForce, OnEveryFaceExceptTies) {
  const CompareCase& c = GetParam();
  const TriangleMesh mesh = Part(c.part, c.resolution, c.slot_width);
  const Agreement a = Compare(mesh, c.tool, SphereDirections(40), c.stride);
  EXPECT_EQ(a.mismatches, 0) << a.first_mismatch;
  RecordProperty("compared", std::to_string(a.compared));
  RecordProperty("ties", std::to_string(a.ties));
  RecordProperty("accessible", std::to_string(a.accessible));
  EXPECT_LE(a.ties, a.compared / 50) << "too many near-tangent ties to be meaningful";
  // Both answers occur, so the comparison is not vacuous.
  EXPECT_GT(a.accessible, 0);
  EXPECT_LT(a.accessible, a.compared - a.ties);
}

ToolSpec Tool(double r, double length = 0, double holder = 0) { return {r, length, holder}; }

INSTANTIATE_TEST_SUITE_P(
    Parts, OracleMatchesBruteForce,
    ::testing::Values(CompareCase{"box", 1, 4, Tool(0), 1}, CompareCase{"box", 1, 4, Tool(3), 1},
                      CompareCase{"pocket_box", 1, 4, Tool(0), 1}, CompareCase{"pocket_box", 1, 4, Tool(2), 1},
                      CompareCase{"pocket_box", 1, 4, Tool(6), 1}, CompareCase{"slot", 1, 4, Tool(1.5), 1},
                      CompareCase{"slot", 1, 10, Tool(3), 1}, CompareCase{"overhang", 1, 4, Tool(0), 1},
                      CompareCase{"overhang", 1, 4, Tool(4), 1}, CompareCase{"overhang", 1, 4, Tool(2, 12, 0), 1},
                      CompareCase{"overhang", 1, 4, Tool(1, 8, 6), 1},
                      CompareCase{"pocket_box", 1, 4, Tool(1, 5, 4), 1}, CompareCase{"bowl", 1, 4, Tool(0), 2},
                      CompareCase{"bowl", 1, 4, Tool(5), 2}, CompareCase{"torus", 1, 4, Tool(0), 3},
                      CompareCase{"torus", 1, 4, Tool(2), 3}),
    [](const ::testing::TestParamInfo<CompareCase>& info) {
      const CompareCase& c = info.param;
      std::string name = c.part + "_w" + std::to_string(static_cast<int>(c.slot_width)) + "_r" +
                         std::to_string(static_cast<int>(c.tool.radius * 10)) + "_L" +
                         std::to_string(static_cast<int>(c.tool.length)) + "_H" +
                         std::to_string(static_cast<int>(c.tool.holder_radius));
      return name;
    });

// Random open triangle soups with degenerate members (zero-area, duplicate, sliver): random
// points on random faces, random directions.
TEST(OracleMatchesBruteForce, RandomSoupsWithDegenerateFaces) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> coord(0.0, 10.0), unit(-1.0, 1.0);
  int64_t compared = 0, ties = 0, mismatches = 0, accessible = 0;
  for (int trial = 0; trial < 12; ++trial) {
    TriangleMesh mesh;
    for (int t = 0; t < 30; ++t) {
      const Vec3 a{coord(rng), coord(rng), coord(rng)};
      const Vec3 b = a + Vec3{unit(rng), unit(rng), unit(rng)} * 3.0;
      const Vec3 c = a + Vec3{unit(rng), unit(rng), unit(rng)} * 3.0;
      const int32_t base = static_cast<int32_t>(mesh.vertices.size());
      mesh.vertices.insert(mesh.vertices.end(), {a, b, c});
      mesh.faces.push_back({base, base + 1, base + 2});
    }
    mesh.faces.push_back(mesh.faces[3]);                            // duplicate
    mesh.faces.push_back({mesh.faces[4][0], mesh.faces[4][0], 1});  // zero area (repeated index)
    const int32_t base = static_cast<int32_t>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), {{1, 1, 1}, {6, 1, 1}, {3.5, 1 + 1e-9, 1}});  // sliver
    mesh.faces.push_back({base, base + 1, base + 2});
    for (double r : {0.0, 0.3, 1.0}) {
      const ToolSpec tool = Tool(r, trial % 3 == 2 ? 4.0 : 0.0, trial % 6 == 5 ? 1.5 * r + 0.5 : 0);
      auto oracle = MustBuild(mesh, tool);
      ASSERT_NE(oracle, nullptr);
      EXPECT_TRUE(oracle->stats().two_sided);
      const BruteForceAccess reference(mesh, tool);
      for (int q = 0; q < 60; ++q) {
        const int32_t f = static_cast<int32_t>(rng() % 30);
        const Vec3 p = RandomPointOnFace(mesh, f, rng);
        const Vec3 n = (rng() % 2 ? 1.0 : -1.0) * FaceNormal(mesh, f);  // either side: open soup
        const Vec3 d = Normalized(Vec3{unit(rng), unit(rng), unit(rng)});
        const Verdict want = reference.Access(p, n, d);
        ++compared;
        if (want == Verdict::kTie) {
          ++ties;
          continue;
        }
        accessible += want == Verdict::kAccessible;
        if ((want == Verdict::kAccessible) != oracle->Accessible(p, n, d)) {
          ++mismatches;
          ADD_FAILURE() << "trial " << trial << " r " << r << " face " << f << " query " << q;
        }
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_LE(ties, compared / 50);
  EXPECT_GT(accessible, compared / 10);
  EXPECT_LT(accessible, compared - ties - compared / 10);
}

// A ray starting on the inflated surface: the ball centre sits `gap` beyond r from a wall.
// It must not self-hit (grazing directions along its own flat face are accessible) and must not
// miss the wall it touches (directions into the wall are blocked).
TEST(AccessibilityOracle, StartOnInflatedSurfaceNeitherSelfHitsNorMissesTheWall) {
  // Floor z = 0 (x in 0..20) and a wall at x = 10 (up to z = 10): an L-shaped step.
  const TriangleMesh step =
      VoxelSolid({0, 10, 20}, {0, 10}, {-5, 0, 10}, [](int i, int, int k) { return k == 0 || i == 1; });
  const double r = 2.0;
  auto oracle = MustBuild(step, Tool(r));
  ASSERT_NE(oracle, nullptr);
  const double delta = oracle->tolerance();
  const Vec3 up{0, 0, 1};
  for (double gap : {0.0, 0.5 * delta, 2 * delta, 1e-3}) {
    const Vec3 p{10 - r - gap, 5, 0};  // ball centre (8 - gap, 5, 2): touches the wall at x = 10
    EXPECT_TRUE(oracle->StartClear(p, up)) << gap;
    EXPECT_TRUE(oracle->Accessible(p, up, up)) << gap;
    EXPECT_TRUE(oracle->Accessible(p, up, {-1, 0, 0})) << "grazing along the floor, gap " << gap;
    EXPECT_TRUE(oracle->Accessible(p, up, {0, 1, 0})) << "parallel to the wall, gap " << gap;
    EXPECT_FALSE(oracle->Accessible(p, up, {1, 0, 0})) << "into the wall, gap " << gap;
    EXPECT_FALSE(oracle->Accessible(p, up, Normalized({1, 0, 0.3}))) << gap;
    // Nearly up but drifting 0.08 towards the wall by its top edge: blocked.
    EXPECT_FALSE(oracle->Accessible(p, up, Normalized({1, 0, 100}))) << gap;
    EXPECT_TRUE(oracle->Accessible(p, up, Normalized({-1, 0, 100}))) << gap;
  }
  // Closer than r - delta to the wall: the t = 0 ball overlaps it, accessible from nowhere.
  const Vec3 tight{10 - r + 10 * delta, 5, 0};
  EXPECT_FALSE(oracle->StartClear(tight, up));
  EXPECT_FALSE(oracle->Accessible(tight, up, up));
  // Line of sight: rays start delta above the floor and graze it without self-hits.
  auto sight = MustBuild(step, Tool(0));
  ASSERT_NE(sight, nullptr);
  const Vec3 q{5, 5, 0};
  EXPECT_TRUE(sight->Accessible(q, up, {-1, 0, 0}));
  EXPECT_TRUE(sight->Accessible(q, up, {0, 1, 0}));
  EXPECT_FALSE(sight->Accessible(q, up, {1, 0, 0}));
  EXPECT_FALSE(sight->Accessible(q, up, {0, 0, -1}));  // d . n < 0
}

// A swept ball that passes a convex box corner where only the corner vertex is near it (every
// nearby point of the edges is the vertex itself): it is blocked at 0.8 r and free at 1.2 r.
// This is the part of the inflated solid that only the capsules' spherical ends represent.
TEST(AccessibilityOracle, PassingAConvexCornerIsDecidedByTheVertexAlone) {
  const TriangleMesh box = VoxelSolid({0, 10}, {0, 10}, {0, 10}, [](int, int, int) { return true; });
  const double r = 1.0;
  auto oracle = MustBuild(box, Tool(r));
  ASSERT_NE(oracle, nullptr);
  const Vec3 corner{10, 10, 10};
  const Vec3 d = Normalized({1, -1, 0});
  const Vec3 n{0, 0, 1};
  for (const auto& [rho, free] :
       std::vector<std::pair<double, bool>>{{0.8, false}, {0.95, false}, {1.05, true}, {1.2, true}}) {
    const Vec3 closest = corner + Normalized({1, 1, 1}) * (rho * r);
    const Vec3 centre = closest - d * 5.0;
    const Vec3 p = centre - n * oracle->centre_offset();
    ASSERT_TRUE(oracle->StartClear(p, n));
    EXPECT_EQ(oracle->Accessible(p, n, d), free) << "rho " << rho;
    const BruteForceAccess reference(box, Tool(r));
    EXPECT_EQ(reference.Access(p, n, d), free ? Verdict::kAccessible : Verdict::kBlocked);
  }
}

// A face with three equal indices is a point obstacle: its ball must still block.
TEST(AccessibilityOracle, PointLikeFaceStillBlocks) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {3, 3, 5}};
  mesh.faces = {{0, 1, 2}, {3, 3, 3}};
  auto oracle = MustBuild(mesh, Tool(1.0));
  ASSERT_NE(oracle, nullptr);
  EXPECT_EQ(oracle->stats().spheres, 1);
  const Vec3 n{0, 0, 1};
  EXPECT_FALSE(oracle->Accessible({3.5, 3, 0}, n, n));  // passes 0.5 from the point
  EXPECT_TRUE(oracle->Accessible({5.5, 3, 0}, n, n));   // passes 2.5 from it
  const BruteForceAccess reference(mesh, Tool(1.0));
  EXPECT_EQ(reference.Access({3.5, 3, 0}, n, n), Verdict::kBlocked);
}

TEST(AccessibilityOracle, SlotNarrowerThanTheToolHasAnUnreachableFloorAndAWideOneAReachable) {
  for (const auto& [width, r, reachable] :
       std::vector<std::tuple<double, double, bool>>{{4, 3, false}, {10, 1.5, true}}) {
    const TriangleMesh slot = Part("slot", 2, width);
    auto oracle = MustBuild(slot, Tool(r));
    ASSERT_NE(oracle, nullptr);
    const auto dirs = SphereDirections(200);
    int floor_faces = 0;
    for (size_t f = 0; f < slot.faces.size(); ++f) {
      const Vec3 c = FaceCentroid(slot, f), n = FaceNormal(slot, f);
      if (!(n.z > 0.99 && std::fabs(c.z - 15) < 1e-9)) continue;
      ++floor_faces;
      EXPECT_EQ(oracle->Accessible(c, n, {0, 0, 1}), reachable) << "width " << width << " face " << f;
      if (!reachable) {
        std::vector<uint8_t> out(dirs.size());
        oracle->AccessibleDirections(c, n, dirs.data(), dirs.size(), out.data());
        EXPECT_EQ(std::count(out.begin(), out.end(), 1), 0) << "face " << f;
      }
    }
    EXPECT_GT(floor_faces, 0);
  }
}

TEST(AccessibilityOracle, OverhangHidesTheBaseFromAboveButNotFromTheOpenSide) {
  const TriangleMesh part = Part("overhang", 2);
  for (double r : {0.0, 1.0}) {
    auto oracle = MustBuild(part, Tool(r));
    ASSERT_NE(oracle, nullptr);
    int under = 0;
    for (size_t f = 0; f < part.faces.size(); ++f) {
      const Vec3 c = FaceCentroid(part, f), n = FaceNormal(part, f);
      if (!(n.z > 0.99 && std::fabs(c.z - 10) < 1e-9 && c.x > 10 + r)) continue;
      ++under;
      EXPECT_FALSE(oracle->Accessible(c, n, {0, 0, 1})) << "face " << f;
      EXPECT_TRUE(oracle->Accessible(c, n, Normalized({1, 0, 0.2}))) << "face " << f;
    }
    EXPECT_GT(under, 0);
  }
}

TEST(AccessibilityOracle, BowlInnerSurfaceIsReachableFromAbove) {
  const TriangleMesh bowl = Part("bowl", 2);
  for (double r : {0.0, 2.0, 5.0}) {
    auto oracle = MustBuild(bowl, Tool(r));
    ASSERT_NE(oracle, nullptr);
    int inner = 0;
    for (size_t f = 0; f < bowl.faces.size(); ++f) {
      const Vec3 c = FaceCentroid(bowl, f), n = FaceNormal(bowl, f);
      const double rho = std::hypot(c.x, c.y);
      if (!(c.z < 20 - 1e-9 && c.z > 1e-9 && rho < 29)) continue;  // the cavity
      ++inner;
      EXPECT_TRUE(oracle->Accessible(c, n, {0, 0, 1})) << "r " << r << " face " << f;
    }
    EXPECT_GT(inner, 100);
  }
}

TEST(AccessibilityOracle, EverySphereFaceIsReachableAlongItsNormal) {
  const TriangleMesh sphere = Part("sphere", 2);
  for (double r : {0.0, 2.0, 50.0}) {
    auto oracle = MustBuild(sphere, Tool(r));
    ASSERT_NE(oracle, nullptr);
    EXPECT_FALSE(oracle->stats().two_sided);
    std::vector<AccessQuery> queries;
    for (size_t f = 0; f < sphere.faces.size(); ++f) {
      queries.push_back({FaceCentroid(sphere, f), FaceNormal(sphere, f), FaceNormal(sphere, f)});
      // Pointing into the part is never accessible.
      queries.push_back({FaceCentroid(sphere, f), FaceNormal(sphere, f), -FaceNormal(sphere, f)});
    }
    std::vector<uint8_t> out;
    ASSERT_TRUE(oracle->AccessibleBatch(queries, &out).ok());
    for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], i % 2 == 0 ? 1 : 0) << i;
  }
}

TEST(AccessibilityOracle, BadInputIsInvalidArgumentNamingTheField) {
  const TriangleMesh box = Part("box");
  auto expect_invalid = [](const absl::StatusOr<std::unique_ptr<AccessibilityOracle>>& s, const std::string& word) {
    EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(std::string(s.status().message()).find(word), std::string::npos) << s.status().message();
  };
  expect_invalid(AccessibilityOracle::Build(box, Tool(-1)), "tool.radius");
  expect_invalid(AccessibilityOracle::Build(box, Tool(std::nan(""))), "tool.radius");
  expect_invalid(AccessibilityOracle::Build(box, Tool(1, -2)), "tool.length");
  expect_invalid(AccessibilityOracle::Build(box, Tool(1, 0, 3)), "holder_radius");
  expect_invalid(AccessibilityOracle::Build(TriangleMesh{}, Tool(1)), "no faces");
  TriangleMesh bad = box;
  bad.faces[5][1] = 100000;
  expect_invalid(AccessibilityOracle::Build(bad, Tool(1)), "face 5");
  TriangleMesh nan = box;
  nan.vertices[3].y = std::numeric_limits<double>::infinity();
  expect_invalid(AccessibilityOracle::Build(nan, Tool(1)), "vertex 3");
  // Degenerate query vectors are "not accessible", never a crash.
  auto oracle = MustBuild(box, Tool(1));
  ASSERT_NE(oracle, nullptr);
  EXPECT_FALSE(oracle->Accessible({20, 15, 20}, {0, 0, 1}, {0, 0, 0}));
  EXPECT_FALSE(oracle->Accessible({20, 15, 20}, {0, 0, 0}, {0, 0, 1}));
  EXPECT_FALSE(oracle->Accessible({20, 15, std::nan("")}, {0, 0, 1}, {0, 0, 1}));
  EXPECT_TRUE(oracle->Accessible({20, 15, 20}, {0, 0, 1}, {0, 0, 5}));  // any length
}

TEST(FaceAccessibility, RowsAreTheOracleAtEachCentroidAndDegenerateFacesAreZero) {
  TriangleMesh part = Part("pocket_box");
  part.faces.push_back({0, 0, 1});  // degenerate
  auto oracle = MustBuild(part, Tool(2));
  ASSERT_NE(oracle, nullptr);
  const std::vector<Vec3> dirs{{0, 0, 1}, Normalized({1, 1, 1}), {0, -1, 0}};
  auto rows = FaceAccessibility(*oracle, part, dirs);
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    ASSERT_EQ((*rows)[k].size(), part.faces.size());
    for (size_t f = 0; f + 1 < part.faces.size(); ++f) {
      EXPECT_EQ((*rows)[k][f] != 0, oracle->Accessible(FaceCentroid(part, f), FaceNormal(part, f), dirs[k]));
    }
    EXPECT_EQ((*rows)[k].back(), 0);
  }
  auto bad = FaceAccessibility(*oracle, part, {{0, 0, 1}, {0, 0, 0}});
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(bad.status().message()).find("direction 1"), std::string::npos);
}

TEST(AccessibilityOracle, BatchIsCancelledByTheStopToken) {
  const TriangleMesh box = Part("box");
  auto oracle = MustBuild(box, Tool(1));
  ASSERT_NE(oracle, nullptr);
  std::vector<AccessQuery> queries(10000, {{20, 15, 20}, {0, 0, 1}, {0, 0, 1}});
  StopToken stop;
  stop.RequestStop();
  std::vector<uint8_t> out;
  EXPECT_EQ(oracle->AccessibleBatch(queries, &out, stop).code(), absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace sp

namespace sp {
namespace {

// Random open soups (with a zero-area face), the pocket box (faces on the support plane,
// concave floors) and an open sheet: the meshes of the combined-call tests below.
std::vector<TriangleMesh> QueryTestMeshes(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coord(0.0, 10.0), unit(-1.0, 1.0);
  std::vector<TriangleMesh> meshes;
  for (int trial = 0; trial < 3; ++trial) {
    TriangleMesh soup;
    for (int t = 0; t < 40; ++t) {
      const Vec3 a{coord(rng), coord(rng), coord(rng)};
      const int32_t base = static_cast<int32_t>(soup.vertices.size());
      soup.vertices.insert(soup.vertices.end(), {a, a + Vec3{unit(rng), unit(rng), unit(rng)} * 3.0,
                                                 a + Vec3{unit(rng), unit(rng), unit(rng)} * 3.0});
      soup.faces.push_back({base, base + 1, base + 2});
    }
    soup.faces.push_back({soup.faces[2][0], soup.faces[2][0], soup.faces[2][1]});  // zero area
    meshes.push_back(soup);
  }
  meshes.push_back(Part("pocket_box"));
  TriangleMesh sheet;  // open 4 x 4 grid in z = 0
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) sheet.vertices.push_back({double(i), double(j), 0.0});
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const int32_t a = i * 5 + j;
      sheet.faces.push_back({a, a + 5, a + 6});
      sheet.faces.push_back({a, a + 6, a + 1});
    }
  }
  meshes.push_back(sheet);
  return meshes;
}

// The visibility map's combined call (one point query for the start) against the two calls it
// replaces, StartClear then AccessibleDirections, on random open soups, the pocket box (faces on
// the support plane, concave floors) and a sheet: tangent-plane samples, grazing directions
// (d . n = 0 exactly), starts inside the part, a zero normal and a non-finite point.
// The oracle built over a shared mesh (no copy) answers as the one built over its own copy, and
// keeps the mesh alive once the caller lets go of it; a null mesh is refused.
TEST(AccessibilityOracle, ASharedMeshGivesTheAnswersOfACopiedOne) {
  std::mt19937_64 rng(77);
  const std::vector<Vec3> dirs = SphereDirections(64);
  for (const TriangleMesh& mesh : QueryTestMeshes(rng)) {
    for (const ToolSpec& tool : {Tool(0), Tool(0.4), Tool(0.4, 2.0, 1.2)}) {
      auto copied = MustBuild(mesh, tool);
      ASSERT_NE(copied, nullptr);
      auto shared = std::make_shared<const TriangleMesh>(mesh);
      std::weak_ptr<const TriangleMesh> watch = shared;
      auto built = AccessibilityOracle::Build(std::move(shared), tool, AccessTolerance{}, AccessSceneOptions{});
      ASSERT_TRUE(built.ok()) << built.status();
      EXPECT_FALSE(watch.expired());  // the oracle holds it
      for (int q = 0; q < 40; ++q) {
        const int32_t f = static_cast<int32_t>(rng() % mesh.faces.size());
        const Vec3 p = RandomPointOnFace(mesh, f, rng);
        const Vec3 n = FaceNormal(mesh, f);
        std::vector<uint8_t> got(dirs.size(), 7), want(dirs.size(), 9);
        EXPECT_EQ((*built)->StartClearAndAccessibleDirections(p, n, dirs.data(), dirs.size(), got.data()),
                  copied->StartClearAndAccessibleDirections(p, n, dirs.data(), dirs.size(), want.data()));
        EXPECT_EQ(got, want) << "face " << f << " query " << q;
      }
      built->reset();
      EXPECT_TRUE(watch.expired());
    }
  }
  auto none = AccessibilityOracle::Build(std::shared_ptr<const TriangleMesh>(), Tool(1), AccessTolerance{},
                                         AccessSceneOptions{});
  EXPECT_EQ(none.status().code(), absl::StatusCode::kInvalidArgument);
}

// Also StartClearForCall on a kept start.
TEST(AccessibilityOracle, StartClearAndAccessibleDirectionsIsStartClearThenAccessibleDirections) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::vector<TriangleMesh> meshes = QueryTestMeshes(rng);
  const std::vector<Vec3> base = SphereDirections(64);
  int64_t compared = 0, clear = 0, blocked_start = 0, plane = 0;
  for (const TriangleMesh& mesh : meshes) {
    for (const ToolSpec& tool : {Tool(0), Tool(0.4), Tool(1.5), Tool(0.4, 2.0, 1.2)}) {
      const double r = tool.radius;
      auto oracle = MustBuild(mesh, tool);
      ASSERT_NE(oracle, nullptr);
      for (int q = 0; q < 80; ++q) {
        const int32_t f = static_cast<int32_t>(rng() % mesh.faces.size());
        Vec3 p = RandomPointOnFace(mesh, f, rng);
        Vec3 n = (rng() % 2 ? 1.0 : -1.0) * FaceNormal(mesh, f);
        if (q == 0) n = {0, 0, 0};
        if (q == 1) p.x = std::numeric_limits<double>::quiet_NaN();
        std::vector<Vec3> dirs = base;
        if (SquaredNorm(n) > 0) {  // grazing: exactly perpendicular to n, both ways
          const Vec3 g = Cross(n, Normalized(Vec3{unit(rng), unit(rng), unit(rng)}));
          dirs.push_back(g);
          dirs.push_back(g * -1.0);
        }
        const int count = q % 3 == 0 ? 3 : static_cast<int>(dirs.size());  // below and above the plane-test size
        std::vector<uint8_t> got(count, 7), want(count, 0);
        const bool start = oracle->StartClearAndAccessibleDirections(p, n, dirs.data(), count, got.data());
        const bool want_start = oracle->StartClear(p, n);
        if (want_start) oracle->AccessibleDirections(p, n, dirs.data(), count, want.data());
        ASSERT_EQ(start, want_start) << "r " << r << " face " << f << " query " << q;
        ASSERT_EQ(got, want) << "r " << r << " face " << f << " query " << q;
        // A kept start's check for a call of `count` directions: the same answer, the plane
        // test asked only by calls that ask it.
        AccessStart kept = oracle->PrepareStart(p, n);
        ASSERT_EQ(oracle->StartClearForCall(kept, count), want_start) << "r " << r << " face " << f << " query " << q;
        if (count < 4) {
          EXPECT_EQ(kept.below_plane, -1);
        }
        ++compared;
        clear += start;
        blocked_start += !start;
        plane += start && oracle->BelowTangentPlane(p, n);
      }
    }
  }
  // Every branch was exercised.
  EXPECT_GT(clear, compared / 10);
  EXPECT_GT(blocked_start, compared / 20);
  EXPECT_GT(plane, 10);
}

// A kept start (PrepareStart, then AccessibleUnitDirections over several direction sets) against
// a fresh AccessibleDirections per set, and the map's unit-direction combined call against the
// plain one: sets below and above the plane-test size in varying order, so each test is first
// asked by either kind of call; zero, non-finite, scaled and grazing directions; a zero normal
// and a non-finite point.
TEST(AccessibilityOracle, AKeptStartGivesTheAnswersOfFreshCalls) {
  std::mt19937_64 rng(4048);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::vector<TriangleMesh> meshes = QueryTestMeshes(rng);
  const std::vector<Vec3> base = SphereDirections(48);
  int64_t calls = 0, reached = 0, settled = 0, blocked_start = 0;
  for (const TriangleMesh& mesh : meshes) {
    for (const ToolSpec& tool : {Tool(0), Tool(0.4), Tool(1.5), Tool(0.4, 2.0, 1.2)}) {
      auto oracle = MustBuild(mesh, tool);
      ASSERT_NE(oracle, nullptr);
      for (int q = 0; q < 60; ++q) {
        const int32_t f = static_cast<int32_t>(rng() % mesh.faces.size());
        Vec3 p = RandomPointOnFace(mesh, f, rng);
        Vec3 n = (rng() % 2 ? 1.0 : -1.0) * FaceNormal(mesh, f) * (q % 4 == 3 ? 2.5 : 1.0);
        if (q == 0) n = {0, 0, 0};
        if (q == 1) p.x = std::numeric_limits<double>::quiet_NaN();
        AccessStart start = oracle->PrepareStart(p, n);
        for (int call = 0; call < 5; ++call) {
          std::vector<Vec3> dirs;
          const int size = (q + call) % 3 == 0 ? 1 + static_cast<int>(rng() % 3) : 4 + static_cast<int>(rng() % 40);
          for (int i = 0; i < size; ++i) dirs.push_back(base[rng() % base.size()] * (i % 5 == 4 ? 3.0 : 1.0));
          if (SquaredNorm(n) > 0 && size > 2) {
            dirs[0] = Cross(n, Normalized(Vec3{unit(rng), unit(rng), unit(rng)}));  // grazing
            dirs[1] = dirs[0] * -1.0;
          }
          if (call == 2 && size > 3) {
            dirs[2] = {0, 0, 0};
            dirs[3] = {std::numeric_limits<double>::infinity(), 0, 0};
          }
          std::vector<Vec3> units;
          for (const Vec3& d : dirs) units.push_back(Normalized(d));
          std::vector<uint8_t> got(dirs.size(), 7), want(dirs.size(), 0);
          oracle->AccessibleUnitDirections(start, units.data(), static_cast<int64_t>(units.size()), got.data());
          oracle->AccessibleDirections(p, n, dirs.data(), static_cast<int64_t>(dirs.size()), want.data());
          ASSERT_EQ(got, want) << "r " << tool.radius << " face " << f << " query " << q << " call " << call;
          std::vector<uint8_t> combined(dirs.size(), 7), plain(dirs.size(), 7);
          const bool clear = oracle->StartClearAndAccessibleUnitDirections(
              p, n, units.data(), static_cast<int64_t>(units.size()), combined.data());
          ASSERT_EQ(clear, oracle->StartClearAndAccessibleDirections(p, n, dirs.data(),
                                                                     static_cast<int64_t>(dirs.size()), plain.data()));
          ASSERT_EQ(combined, plain) << "r " << tool.radius << " face " << f << " query " << q << " call " << call;
          ++calls;
          for (uint8_t g : got) reached += g;
        }
        settled += start.below_plane == 1;
        blocked_start += start.start_clear == 0;
      }
    }
  }
  // Every branch was exercised.
  EXPECT_GT(reached, calls);
  EXPECT_GT(settled, 10);
  EXPECT_GT(blocked_start, 10);
}

// Many points along one direction (AccessibleAlong) against each point's own call
// (AccessibleUnitDirections over a set holding that direction): call sizes below and above the
// plane-test size, kept starts asked first by either kind of call, points in random order with
// repeats, zero normals, non-finite points, grazing and non-facing directions.
TEST(AccessibilityOracle, AccessibleAlongIsEachPointsOwnCall) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::vector<TriangleMesh> meshes = QueryTestMeshes(rng);
  const std::vector<Vec3> base = SphereDirections(24);
  int64_t compared = 0, reached = 0;
  for (const TriangleMesh& mesh : meshes) {
    for (const ToolSpec& tool : {Tool(0), Tool(0.4), Tool(1.5), Tool(0.4, 2.0, 1.2)}) {
      auto oracle = MustBuild(mesh, tool);
      ASSERT_NE(oracle, nullptr);
      std::vector<Vec3> points, normals;
      for (int q = 0; q < 70; ++q) {
        const int32_t f = static_cast<int32_t>(rng() % mesh.faces.size());
        Vec3 p = RandomPointOnFace(mesh, f, rng);
        Vec3 n = (rng() % 2 ? 1.0 : -1.0) * FaceNormal(mesh, f);
        if (q == 0) n = {0, 0, 0};
        if (q == 1) p.z = std::numeric_limits<double>::infinity();
        points.push_back(p);
        normals.push_back(n);
      }
      std::vector<AccessStart> along(points.size()), own(points.size());
      for (size_t i = 0; i < points.size(); ++i) along[i] = own[i] = oracle->PrepareStart(points[i], normals[i]);
      for (int round = 0; round < 4; ++round) {
        std::vector<Vec3> set;
        const int size = round % 2 == 0 ? 2 : 12;
        for (int i = 0; i < size; ++i) set.push_back(Normalized(base[rng() % base.size()]));
        if (round == 3) set[0] = Normalized(Cross(normals[5], Vec3{unit(rng), unit(rng), unit(rng)}));
        std::vector<std::vector<uint8_t>> want(points.size(), std::vector<uint8_t>(set.size()));
        for (size_t i = 0; i < points.size(); ++i) {
          oracle->AccessibleUnitDirections(own[i], set.data(), static_cast<int64_t>(set.size()), want[i].data());
        }
        for (size_t k = 0; k < set.size(); ++k) {
          std::vector<AccessStart*> which;
          std::vector<size_t> index;
          for (int j = 0; j < 90; ++j) {  // random order, with repeats
            index.push_back(rng() % points.size());
            which.push_back(&along[index.back()]);
          }
          const std::vector<int64_t> counts(which.size(), static_cast<int64_t>(set.size()));
          std::vector<uint8_t> got(which.size(), 7);
          oracle->AccessibleAlong(which.data(), counts.data(), static_cast<int64_t>(which.size()), set[k], got.data());
          for (size_t j = 0; j < which.size(); ++j) {
            ASSERT_EQ(got[j], want[index[j]][k]) << "r " << tool.radius << " point " << index[j] << " round " << round;
            reached += got[j];
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GT(reached, compared / 10);
  EXPECT_LT(reached, compared * 9 / 10);
}

// PointAccessibility keeping the points' starts over several calls (the plan's search and
// refinement) gives the rows of calls without them; a kept vector of the wrong size is refused.
TEST(PointAccessibility, KeptStartsGiveTheRowsOfFreshCalls) {
  const TriangleMesh part = Part("pocket_box");
  auto oracle = MustBuild(part, Tool(0.4));
  ASSERT_NE(oracle, nullptr);
  std::vector<Vec3> points, normals;
  for (int32_t f = 0; f < static_cast<int32_t>(part.faces.size()); ++f) {
    points.push_back(FaceCentroid(part, f));
    normals.push_back(f % 9 == 0 ? Vec3{0, 0, 0} : FaceNormal(part, f) * (f % 2 ? 1.0 : -1.0));
  }
  const std::vector<Vec3> all = SphereDirections(40);
  std::vector<AccessStart> starts;
  int64_t reached = 0;
  for (const std::vector<Vec3>& dirs :
       {std::vector<Vec3>(all.begin(), all.begin() + 2), all, std::vector<Vec3>(all.begin() + 5, all.begin() + 11)}) {
    auto kept = PointAccessibility(*oracle, points, normals, dirs, {}, nullptr, &starts);
    auto fresh = PointAccessibility(*oracle, points, normals, dirs);
    ASSERT_TRUE(kept.ok() && fresh.ok());
    EXPECT_EQ(*kept, *fresh);
    EXPECT_EQ(starts.size(), points.size());
    for (const auto& row : *kept) reached += std::count(row.begin(), row.end(), 1);
  }
  EXPECT_GT(reached, 100);
  std::vector<AccessStart> wrong(3);
  EXPECT_EQ(PointAccessibility(*oracle, points, normals, all, {}, nullptr, &wrong).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace sp
