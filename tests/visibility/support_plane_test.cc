// The tangent-plane test (support_plane.h): the vertex box tree against a loop over all
// vertices, on random clouds, flat and degenerate sets and planes placed exactly at a vertex;
// then the oracle with the test against the oracle without it and the brute-force swept ball,
// and the known cases (a sphere lies under every tangent plane, a pocket floor does not).
#include "core/visibility/support_plane.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/mesh/load_mesh.h"
#include "core/mesh/part_generators.h"
#include "core/sampling/sphere_directions.h"
#include "core/visibility/accessibility_oracle.h"
#include "gtest/gtest.h"
#include "tests/visibility/brute_force_access.h"

namespace sp {
namespace {

using testing::BruteForceAccess;
using testing::Verdict;
using visibility_internal::VertexBoxTree;

// The definition of AllBelow() written directly: every referenced vertex, the same margin.
bool AllBelowReference(const TriangleMesh& mesh, const Vec3& p, const Vec3& n, double tau) {
  if (!IsFinite(p) || !IsFinite(n) || !std::isfinite(tau)) return false;
  std::vector<char> used(mesh.vertices.size(), 0);
  double scale = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  for (const Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) used[f[k]] = 1;
  }
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v]) continue;
    for (int k = 0; k < 3; ++k) scale = std::max(scale, std::fabs(mesh.vertices[v][k]));
  }
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (used[v] && !(Dot(mesh.vertices[v] - p, n) <= tau - 1e-12 * scale)) return false;
  }
  return true;
}

double MaxHeight(const TriangleMesh& mesh, const Vec3& p, const Vec3& n) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) best = std::max(best, Dot(mesh.vertices[f[k]] - p, n));
  }
  return best;
}

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const Vec3 v{g(rng), g(rng), g(rng)};
    if (Norm(v) > 1e-6) return Normalized(v);
  }
}

// Random vertices (some repeated, a flat cluster, some never referenced) and random faces.
TriangleMesh RandomCloud(int vertices, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  TriangleMesh mesh;
  for (int i = 0; i < vertices; ++i) {
    if (i % 7 == 3 && i > 0) {
      mesh.vertices.push_back(mesh.vertices[i / 2]);  // duplicate position
    } else if (i % 5 == 1) {
      mesh.vertices.push_back({u(rng), u(rng), 2.5});  // on the plane z = 2.5
    } else {
      mesh.vertices.push_back({u(rng), u(rng), u(rng)});
    }
  }
  std::uniform_int_distribution<int32_t> pick(0, vertices - 1);
  const int faces = std::max(1, vertices / 2);
  for (int f = 0; f < faces; ++f) mesh.faces.push_back({pick(rng), pick(rng), pick(rng)});
  mesh.vertices.push_back({0, 0, 1e6});  // unreferenced: must not count
  return mesh;
}

TEST(VertexBoxTree, AgreesWithEveryVertexLoopOnRandomClouds) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int64_t compared = 0, below = 0, budget_refusals = 0;
  for (const int size : {1, 3, 8, 9, 17, 100, 1000, 6000}) {
    SCOPED_TRACE(size);
    const TriangleMesh mesh = RandomCloud(size, rng);
    const VertexBoxTree tree(mesh, /*leaf_budget=*/int64_t{1} << 40);
    const VertexBoxTree budgeted(mesh, /*leaf_budget=*/2);
    for (int q = 0; q < 300; ++q) {
      // Planes through a vertex, through random points, along the axes (ties on the flat
      // cluster) and tilted a hair off them.
      Vec3 p = q % 3 == 0 ? mesh.vertices[mesh.faces[q % mesh.faces.size()][0]]
                          : Vec3{10 * u(rng), 10 * u(rng), 10 * u(rng)};
      Vec3 n = RandomUnit(rng);
      if (q % 4 == 1) n = {0, 0, q % 8 == 1 ? 1.0 : -1.0};
      if (q % 4 == 2) n = Normalized({1e-13 * u(rng), 1e-13 * u(rng), 1.0});
      if (q % 13 == 5) n = n * 3.5;  // heights are (v - p) . n for any n, unit or not
      if (q % 11 == 0) p = {0, 0, 2.5};
      const double top = MaxHeight(mesh, p, n);
      const double scale = 10.0 + Norm(p);
      for (const double tau : {top - 1e-3, top, top + 1e-12 * scale, top + 2e-12 * scale, top + 1e-3, 10 * u(rng)}) {
        const bool want = AllBelowReference(mesh, p, n, tau);
        ASSERT_EQ(tree.AllBelow(p, n, tau), want) << "query " << q << " tau - top " << tau - top;
        // A tight budget may only turn "yes" into "not shown".
        const bool quick = budgeted.AllBelow(p, n, tau);
        ASSERT_TRUE(!quick || want) << "query " << q;
        budget_refusals += want && !quick;
        ++compared;
        below += want;
      }
    }
  }
  // Both answers are common, so the comparison is not vacuous; the budget of 2 leaves bites.
  EXPECT_GT(budget_refusals, 0);
  EXPECT_GT(below, compared / 5);
  EXPECT_LT(below, compared - compared / 5);
}

// Point sets of curved surfaces, where nodes carry caps (support_plane.h) and tangent planes come
// within round-off of many vertices at once: spheres, an ellipsoid (two curvatures), a torus
// (saddles inside), a cylinder (flat along its axis), a bumpy sphere and a saddle height field.
std::vector<std::pair<std::string, TriangleMesh>> CurvedSurfaces(std::mt19937_64& rng) {
  std::vector<std::pair<std::string, TriangleMesh>> out;
  out.emplace_back("sphere", Icosphere(3.0, 4));
  TriangleMesh ellipsoid = Icosphere(1.0, 4);
  for (Vec3& v : ellipsoid.vertices) v = {5.0 * v.x, 2.0 * v.y, 0.7 * v.z};
  out.emplace_back("ellipsoid", ellipsoid);
  out.emplace_back("torus", Torus(20, 8, 120, 60));
  std::vector<std::pair<double, double>> profile;
  for (int k = 0; k <= 40; ++k) profile.emplace_back(2.0, k * 0.25);
  out.emplace_back("cylinder", Lathe(profile, 90));
  std::uniform_real_distribution<double> bump(-1e-3, 1e-3);
  TriangleMesh bumpy = Icosphere(1.0, 4);
  for (Vec3& v : bumpy.vertices) v = v * (1.0 + bump(rng));
  out.emplace_back("bumpy_sphere", bumpy);
  TriangleMesh saddle;
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 40; ++i) {
      const double x = (i - 19.5) * 0.1, y = (j - 19.5) * 0.1;
      saddle.vertices.push_back({x, y, 0.3 * x * x - 0.1 * y * y + 0.05 * x * y});
    }
  }
  for (int j = 0; j + 1 < 40; ++j) {
    for (int i = 0; i + 1 < 40; ++i) {
      const int32_t v = j * 40 + i;
      saddle.faces.push_back({v, v + 1, v + 41});
      saddle.faces.push_back({v, v + 41, v + 40});
    }
  }
  out.emplace_back("saddle", saddle);
  return out;
}

TEST(VertexBoxTree, AgreesWithEveryVertexLoopOnCurvedSurfaces) {
  std::mt19937_64 rng(1213);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& [name, mesh] : CurvedSurfaces(rng)) {
    SCOPED_TRACE(name);
    const VertexBoxTree tree(mesh, /*leaf_budget=*/int64_t{1} << 40);
    EXPECT_GT(tree.capped_node_count(), 0);
    int64_t compared = 0, below = 0;
    for (int q = 0; q < 400; ++q) {
      // Tangent planes at face centroids (the oracle's queries), some tilted by a hair or a
      // little, some through a vertex, some with a normal of another length.
      const Face& f = mesh.faces[(q * 7919) % mesh.faces.size()];
      const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
      Vec3 p = q % 5 == 4 ? a : (a + b + c) / 3.0;
      Vec3 n = Normalized(Cross(b - a, c - a));
      if (q % 4 == 1) n = Normalized(n + Vec3{u(rng), u(rng), u(rng)} * 1e-3);
      if (q % 4 == 2) n = Normalized(n + Vec3{u(rng), u(rng), u(rng)} * 3e-2);
      if (q % 9 == 3) n = -n;
      if (q % 7 == 6) n = n * 0.25;
      const double top = MaxHeight(mesh, p, n);
      const double scale = 25.0;
      for (const double tau : {top - 1e-3, top - 1e-7, top, top + 1e-12 * scale, top + 2e-12 * scale, top + 1e-9,
                               top + 1e-6, top + 1e-3}) {
        const bool want = AllBelowReference(mesh, p, n, tau);
        ASSERT_EQ(tree.AllBelow(p, n, tau), want) << "query " << q << " tau - top " << tau - top;
        ++compared;
        below += want;
      }
    }
    EXPECT_GT(below, compared / 5);
    EXPECT_LT(below, compared - compared / 5);
  }
}

TEST(VertexBoxTree, FlatDegenerateAndNonFiniteInputs) {
  TriangleMesh flat;  // a 30 x 30 grid on z = 0
  for (int j = 0; j < 30; ++j) {
    for (int i = 0; i < 30; ++i) flat.vertices.push_back({i * 0.1, j * 0.1, 0.0});
  }
  for (int j = 0; j + 1 < 30; ++j) {
    for (int i = 0; i + 1 < 30; ++i) {
      const int32_t v = j * 30 + i;
      flat.faces.push_back({v, v + 1, v + 31});
    }
  }
  const VertexBoxTree tree(flat);
  EXPECT_EQ(tree.point_count(), static_cast<int64_t>(flat.vertices.size()) - 1);  // (0, 29)
  const Vec3 p{1.0, 1.0, 0.0};
  EXPECT_TRUE(tree.AllBelow(p, {0, 0, 1}, 1e-9));
  EXPECT_TRUE(tree.AllBelow(p, {0, 0, -1}, 1e-9));
  EXPECT_FALSE(tree.AllBelow(p, {0, 0, 1}, 0.0));                  // the margin makes a touching plane "no"
  EXPECT_FALSE(tree.AllBelow(p, Normalized({1e-6, 0, 1}), 1e-9));  // tilted: x = 2.9 rises
  EXPECT_TRUE(tree.AllBelow(p, Normalized({1e-6, 0, 1}), 3e-6));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(tree.AllBelow({nan, 0, 0}, {0, 0, 1}, 1.0));
  EXPECT_FALSE(tree.AllBelow(p, {0, 0, nan}, 1.0));
  EXPECT_FALSE(tree.AllBelow(p, {0, 0, 1}, std::numeric_limits<double>::infinity()));
  const VertexBoxTree empty{TriangleMesh{}};
  EXPECT_EQ(empty.point_count(), 0);
  EXPECT_TRUE(empty.AllBelow(p, {0, 0, 1}, 0.0));
}

std::unique_ptr<AccessibilityOracle> MustBuild(const TriangleMesh& mesh, const ToolSpec& tool, bool culling) {
  AccessSceneOptions scene;
  scene.support_plane_culling = culling;
  auto oracle = AccessibilityOracle::Build(mesh, tool, AccessTolerance{}, scene);
  EXPECT_TRUE(oracle.ok()) << oracle.status();
  return oracle.ok() ? std::move(*oracle) : nullptr;
}

struct Case {
  std::string name;
  TriangleMesh mesh;
  ToolSpec tool;
};

TriangleMesh Part(const std::string& name, int resolution) {
  PartOptions options;
  options.resolution = resolution;
  return *MakePart(name, options);
}

std::vector<Case> Cases() {
  std::vector<Case> out;
  out.push_back({"sphere_r2", Icosphere(10, 3), {2.0, 0, 0}});
  out.push_back({"torus_r3", Torus(20, 8, 96, 32), {3.0, 0, 0}});
  out.push_back({"torus_r3_holder", Torus(20, 8, 96, 32), {3.0, 4.0, 9.0}});
  out.push_back({"pocket_box_r05", Part("pocket_box", 2), {0.5, 0, 0}});
  out.push_back({"pocket_box_r0", Part("pocket_box", 2), {0.0, 0, 0}});
  out.push_back({"overhang_r05_L3", Part("overhang", 2), {0.5, 3.0, 0}});
  out.push_back({"bowl_r1", Part("bowl", 3), {1.0, 0, 0}});
  LoadOptions options;
  options.weld.relative_tolerance = 1e-6;
  auto block = LoadMeshFile(std::string(SP_SOURCE_DIR) + "/examples/block_featuretype.stl", options);
  EXPECT_TRUE(block.ok()) << block.status();
  if (block.ok()) out.push_back({"block_r00625", block->mesh, {0.0625, 0, 0}});
  return out;
}

// Same answers with and without the test; every sample it settles is checked against the
// brute force along every fourth direction, and its plane against all vertices directly.
TEST(TangentPlaneTest, ChangesNoAnswerAndAgreesWithBruteForce) {
  const std::vector<Vec3> sphere = SphereDirections(48);
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    auto with = MustBuild(c.mesh, c.tool, true);
    auto without = MustBuild(c.mesh, c.tool, false);
    ASSERT_NE(with, nullptr);
    ASSERT_NE(without, nullptr);
    const BruteForceAccess reference(c.mesh, c.tool);
    const double tau = with->centre_offset() - with->clearance_radius();
    int64_t settled = 0, samples = 0, compared = 0, disagreements = 0, brute = 0, ties = 0;
    std::vector<uint8_t> a(sphere.size()), b(sphere.size());
    const int stride = std::max<int>(1, static_cast<int>(c.mesh.faces.size()) / 150);
    for (size_t f = 0; f < c.mesh.faces.size(); f += stride) {
      const int32_t face = static_cast<int32_t>(f);
      const Vec3 n = FaceNormal(c.mesh, face);
      if (SquaredNorm(n) == 0) continue;
      const Vec3 p = FaceCentroid(c.mesh, face);
      ++samples;
      const bool below = with->BelowTangentPlane(p, n);
      EXPECT_FALSE(without->BelowTangentPlane(p, n));
      if (below) {
        ++settled;
        ASSERT_LT(MaxHeight(c.mesh, p, n), tau) << "face " << f;
        EXPECT_TRUE(with->StartClear(p, n));
      }
      with->AccessibleDirections(p, n, sphere.data(), static_cast<int64_t>(sphere.size()), a.data());
      without->AccessibleDirections(p, n, sphere.data(), static_cast<int64_t>(sphere.size()), b.data());
      for (size_t k = 0; k < sphere.size(); ++k) {
        ++compared;
        if (a[k] == b[k] && !(below && (k + f) % 4 == 0)) continue;
        disagreements += a[k] != b[k];
        const Verdict v = reference.Access(p, n, sphere[k]);
        ++brute;
        if (v == Verdict::kTie) {
          ++ties;
          continue;
        }
        ASSERT_EQ(a[k] != 0, v == Verdict::kAccessible)
            << "face " << f << " direction " << k << (below ? " (settled by the plane)" : "");
      }
    }
    RecordProperty(c.name + "_settled", std::to_string(settled) + "/" + std::to_string(samples));
    EXPECT_LE(disagreements, compared / 1000 + 1);
    EXPECT_LE(ties, brute / 50 + 2);
    // Every case has samples on its convex hull (outer walls, the top); the torus and the sphere
    // more than a third.
    EXPECT_GT(settled, 0);
    const bool sphere_case = c.name.rfind("sphere", 0) == 0;
    if (sphere_case) {
      EXPECT_EQ(settled, samples);
    } else {
      EXPECT_LT(settled, samples);
    }
    if (c.name.rfind("torus", 0) == 0) {
      EXPECT_GT(settled, samples / 3);
    }
  }
}

// Known cases: the floor of a pocket and the inner equator of a torus are not under their
// tangent planes; the outer equator and the flat bottom of a box part are.
TEST(TangentPlaneTest, KnownFacesOfPocketAndTorus) {
  const TriangleMesh torus = Torus(20, 8, 96, 32);
  auto oracle = MustBuild(torus, {1.0, 0, 0}, true);
  ASSERT_NE(oracle, nullptr);
  EXPECT_TRUE(oracle->BelowTangentPlane({28, 0, 0}, {1, 0, 0}));    // outer equator
  EXPECT_FALSE(oracle->BelowTangentPlane({12, 0, 0}, {-1, 0, 0}));  // inner equator
  EXPECT_TRUE(oracle->BelowTangentPlane({20, 0, 8}, {0, 0, 1}));    // top circle
  const TriangleMesh box = Part("pocket_box", 2);
  auto box_oracle = MustBuild(box, {0.5, 0, 0}, true);
  ASSERT_NE(box_oracle, nullptr);
  Vec3 lo = box.vertices[0], hi = lo;
  for (const Vec3& v : box.vertices) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
  }
  const Vec3 centre = (lo + hi) * 0.5;
  EXPECT_TRUE(box_oracle->BelowTangentPlane({centre.x, centre.y, lo.z}, {0, 0, -1}));  // bottom
  // The pocket floor: every upward face strictly between the bottom and the top.
  int pocket_faces = 0;
  for (size_t f = 0; f < box.faces.size(); ++f) {
    const Vec3 n = FaceNormal(box, static_cast<int32_t>(f));
    const Vec3 p = FaceCentroid(box, static_cast<int32_t>(f));
    if (n.z > 0.99 && p.z < hi.z - 1e-6 && p.z > lo.z + 1e-6) {
      ++pocket_faces;
      EXPECT_FALSE(box_oracle->BelowTangentPlane(p, n)) << "face " << f;
    }
  }
  EXPECT_GT(pocket_faces, 0);
}

}  // namespace
}  // namespace sp
