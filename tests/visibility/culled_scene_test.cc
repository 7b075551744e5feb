// The culled inflated scene (strips, patches, culled concave edges; inflated_pieces.h) against
// the earlier all-capsule scene (AccessSceneOptions::full_capsules) and the brute-force swept
// ball, on finely tessellated parts where the tool is several edge lengths wide, with grazing
// directions and directions just past convex edges; plus rays aimed exactly at the seams
// between offset faces, strips and patches.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "core/common/angles.h"
#include "core/mesh/load_mesh.h"
#include "core/mesh/part_generators.h"
#include "core/sampling/sphere_directions.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/inflated_pieces.h"
#include "gtest/gtest.h"
#include "tests/visibility/brute_force_access.h"

namespace sp {
namespace {

using testing::BruteForceAccess;
using testing::Verdict;
using visibility_internal::BuildInflatedPieces;
using visibility_internal::InflatedPieces;

// The culled scene with the default tangent-plane test, or the full-capsule scene without it
// (the earlier construction, every answer from a cast).
std::unique_ptr<AccessibilityOracle> MustBuild(const TriangleMesh& mesh, const ToolSpec& tool, bool full_capsules) {
  AccessSceneOptions scene;
  scene.full_capsules = full_capsules;
  scene.support_plane_culling = !full_capsules;
  auto oracle = AccessibilityOracle::Build(mesh, tool, AccessTolerance{}, scene);
  EXPECT_TRUE(oracle.ok()) << oracle.status();
  return oracle.ok() ? std::move(*oracle) : nullptr;
}

struct Query {
  Vec3 p, n, d;
};

// Directions for a sample on face f: a Fibonacci set, grazing directions (d . n from 0 to 0.1),
// and directions just past each edge of f: across the edge along the neighbour's plane, tilted
// slightly below and above it (they skim the edge's strip).
std::vector<Vec3> DirectionsFor(const TriangleMesh& mesh, int32_t f,
                                const std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>>& edge_faces,
                                const std::vector<Vec3>& sphere) {
  std::vector<Vec3> out = sphere;
  const Vec3 n = FaceNormal(mesh, f);
  const Vec3 e1 = AnyOrthogonal(n), e2 = Cross(n, e1);
  for (int k = 0; k < 8; ++k) {
    const double phi = 0.7 + k * 2.0 * kPi / 8;
    const Vec3 t = e1 * std::cos(phi) + e2 * std::sin(phi);
    for (double s : {0.0, 1e-3, 0.02, 0.1}) out.push_back(Normalized(t + n * s));
  }
  const Face& face = mesh.faces[f];
  for (int k = 0; k < 3; ++k) {
    const int32_t a = face[k], b = face[(k + 1) % 3];
    const auto it = edge_faces.find(std::minmax(a, b));
    if (it == edge_faces.end()) continue;
    for (int32_t g : it->second) {
      if (g == f) continue;
      const Vec3 ng = FaceNormal(mesh, g);
      if (SquaredNorm(ng) == 0) continue;
      const Vec3 edge = Normalized(mesh.vertices[b] - mesh.vertices[a]);
      Vec3 across = Normalized(Cross(ng, edge));
      if (Dot(across, FaceCentroid(mesh, g) - mesh.vertices[a]) < 0) across = -across;
      for (double s : {-0.01, 0.0, 0.003, 0.02, 0.06}) out.push_back(Normalized(across + ng * s));
    }
  }
  return out;
}

std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> EdgeFaces(const TriangleMesh& mesh) {
  std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> out;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int32_t a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      if (a != b) out[std::minmax(a, b)].push_back(static_cast<int32_t>(f));
    }
  }
  return out;
}

struct Tally {
  int64_t compared = 0;       // rays compared culled vs full capsules
  int64_t disagreements = 0;  // culled != full (each must be a brute-force tie)
  int64_t brute_checked = 0;  // rays also compared with the brute force
  int64_t brute_ties = 0;
  int64_t brute_mismatches = 0;
  int64_t accessible = 0;
  std::string first_failure;
};

// Every ray: culled vs full capsules (a disagreement must be a brute-force tie); every
// `brute_stride`-th ray (and every disagreement): both vs the brute force.
void CompareScenes(const TriangleMesh& mesh, const ToolSpec& tool, const std::vector<Query>& queries, int brute_stride,
                   Tally* tally) {
  auto culled = MustBuild(mesh, tool, false);
  auto full = MustBuild(mesh, tool, true);
  ASSERT_NE(culled, nullptr);
  ASSERT_NE(full, nullptr);
  const BruteForceAccess reference(mesh, tool);
  for (size_t i = 0; i < queries.size(); ++i) {
    const Query& q = queries[i];
    const bool a = culled->Accessible(q.p, q.n, q.d);
    const bool b = full->Accessible(q.p, q.n, q.d);
    ++tally->compared;
    tally->accessible += a;
    const bool disagree = a != b;
    tally->disagreements += disagree;
    if (!disagree && i % brute_stride != 0) continue;
    const Verdict v = reference.Access(q.p, q.n, q.d);
    ++tally->brute_checked;
    if (v == Verdict::kTie) {
      ++tally->brute_ties;
      continue;
    }
    const bool want = v == Verdict::kAccessible;
    if (a != want || b != want) {
      if (tally->brute_mismatches++ == 0) {
        tally->first_failure = "query " + std::to_string(i) + " p (" + std::to_string(q.p.x) + ", " +
                               std::to_string(q.p.y) + ", " + std::to_string(q.p.z) + ") d (" + std::to_string(q.d.x) +
                               ", " + std::to_string(q.d.y) + ", " + std::to_string(q.d.z) + "): reference " +
                               (want ? "accessible" : "blocked") + ", culled " + (a ? "accessible" : "blocked") +
                               ", full " + (b ? "accessible" : "blocked");
      }
    }
  }
}

std::vector<Query> CentroidQueries(const TriangleMesh& mesh, int stride, int sphere_count) {
  const auto edge_faces = EdgeFaces(mesh);
  const auto sphere = SphereDirections(sphere_count);
  std::vector<Query> out;
  for (size_t f = 0; f < mesh.faces.size(); f += stride) {
    const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(f));
    if (SquaredNorm(n) == 0) continue;
    for (const Vec3& d : DirectionsFor(mesh, static_cast<int32_t>(f), edge_faces, sphere)) {
      out.push_back({FaceCentroid(mesh, static_cast<int32_t>(f)), n, d});
    }
  }
  return out;
}

void ExpectAgreement(const Tally& t) {
  EXPECT_EQ(t.brute_mismatches, 0) << t.first_failure;
  // Disagreements between the two scenes are allowed only inside the tie band, and rarely.
  EXPECT_LE(t.disagreements, t.compared / 1000 + 2);
  EXPECT_LE(t.brute_ties, t.brute_checked / 50 + 2);
  EXPECT_GT(t.brute_checked, 200);
  // Both answers occur often, so the comparison is not vacuous.
  EXPECT_GT(t.accessible, t.compared / 10);
  EXPECT_LT(t.accessible, t.compared - t.compared / 10);
}

struct FineCase {
  std::string name;
  TriangleMesh mesh;
  double radius;
  double length;
};

class CulledSceneOnFineParts : public ::testing::TestWithParam<int> {};

FineCase MakeFineCase(int which) {
  switch (which) {
    case 0:  // icosphere, 5120 faces, edges about 1.4: r = 6 is about 4 edge lengths
      return {"sphere5120_r6", Icosphere(20, 4), 6.0, 0.0};
    case 1:  // torus, 6144 faces, edges 1.3-1.8; the hole (radius 12) fits r = 5
      return {"torus6144_r5", Torus(20, 8, 96, 32), 5.0, 0.0};
    case 2:  // the same with a finite length: rays end inside the inflated part
      return {"torus6144_r3_L10", Torus(20, 8, 96, 32), 3.0, 10.0};
    default: {  // the bowl: a concave spherical cavity (culled concave edges) and a rim
      PartOptions options;
      options.resolution = 4;
      return {"bowl_r4", *MakePart("bowl", options), 4.0, 0.0};
    }
  }
}

TEST_P(CulledSceneOnFineParts, AgreesWithFullCapsulesAndBruteForce) {
  const FineCase c = MakeFineCase(GetParam());
  SCOPED_TRACE(c.name);
  const ToolSpec tool{c.radius, c.length, 0.0};
  auto culled = MustBuild(c.mesh, tool, false);
  ASSERT_NE(culled, nullptr);
  // The culled scene really is culled: strips instead of capsules on the smooth surface.
  const AccessSceneStats& stats = culled->stats();
  EXPECT_GT(stats.strips, 0);
  EXPECT_GT(stats.patches + stats.culled_vertices, 0);
  RecordProperty("strips", std::to_string(stats.strips));
  RecordProperty("capsules", std::to_string(stats.capsules));
  RecordProperty("patches", std::to_string(stats.patches));
  RecordProperty("culled_edges", std::to_string(stats.culled_edges));
  const int stride = std::max<int>(1, static_cast<int>(c.mesh.faces.size()) / 150);
  const auto queries = CentroidQueries(c.mesh, stride, 24);
  Tally tally;
  CompareScenes(c.mesh, tool, queries, 7, &tally);
  RecordProperty("compared", std::to_string(tally.compared));
  RecordProperty("disagreements", std::to_string(tally.disagreements));
  ExpectAgreement(tally);
}

INSTANTIATE_TEST_SUITE_P(Parts, CulledSceneOnFineParts, ::testing::Values(0, 1, 2, 3),
                         [](const ::testing::TestParamInfo<int>& info) { return MakeFineCase(info.param).name; });

// Real parts with sharp edges (capsules), fillets (strips) and concave features (culled edges):
// the example meshes, with tools of about 1 % and 4 % of their size.
TEST(CulledScene, ExamplePartsAgreeWithFullCapsulesAndBruteForce) {
  for (const std::string name : {"block_featuretype.stl", "fandisk.obj"}) {
    SCOPED_TRACE(name);
    LoadOptions options;
    options.weld.relative_tolerance = 1e-6;
    auto loaded = LoadMeshFile(std::string(SP_SOURCE_DIR) + "/examples/" + name, options);
    ASSERT_TRUE(loaded.ok()) << loaded.status();
    const TriangleMesh& mesh = loaded->mesh;
    Vec3 lo = mesh.vertices[0], hi = lo;
    for (const Vec3& v : mesh.vertices) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
      }
    }
    const double size = Norm(hi - lo);
    const int stride = std::max<int>(1, static_cast<int>(mesh.faces.size()) / 80);
    const auto queries = CentroidQueries(mesh, stride, 24);
    for (const double fraction : {0.01, 0.04}) {
      SCOPED_TRACE(fraction);
      const ToolSpec tool{fraction * size, 0, 0};
      auto culled = MustBuild(mesh, tool, false);
      ASSERT_NE(culled, nullptr);
      EXPECT_GT(culled->stats().strips, 0);
      Tally tally;
      CompareScenes(mesh, tool, queries, 9, &tally);
      const std::string key = name.substr(0, 5) + "_" + std::to_string(static_cast<int>(fraction * 100));
      RecordProperty(key + "_compared", std::to_string(tally.compared));
      RecordProperty(key + "_brute", std::to_string(tally.brute_checked));
      RecordProperty(key + "_accessible", std::to_string(tally.accessible));
      RecordProperty(key + "_disagreements", std::to_string(tally.disagreements));
      ExpectAgreement(tally);
    }
  }
}

TEST(CulledScene, ClosedSmoothPartsHaveNoCapsulesAndConcaveEdgesAreCulled) {
  auto torus = MustBuild(Torus(20, 8, 96, 32), ToolSpec{5.0, 0, 0}, false);
  ASSERT_NE(torus, nullptr);
  EXPECT_FALSE(torus->stats().two_sided);
  EXPECT_EQ(torus->stats().capsules, 0);
  EXPECT_EQ(torus->stats().spheres, 0);
  // The inner half's edges along the major circle are concave (about 3.75 degrees).
  EXPECT_GT(torus->stats().culled_edges, 96 * 32 / 4);
  EXPECT_GT(torus->stats().culled_vertices, 0);  // saddle vertices of the inner half
  auto full = MustBuild(Torus(20, 8, 96, 32), ToolSpec{5.0, 0, 0}, true);
  ASSERT_NE(full, nullptr);
  EXPECT_EQ(full->stats().capsules, 96 * 32 * 3);  // 6144 faces, 9216 edges
  EXPECT_EQ(full->stats().strips, 0);
  EXPECT_EQ(full->stats().patches, 0);
  // A box's edges are 90 degrees: they keep native capsules and their ends are the vertex balls.
  const TriangleMesh box = VoxelSolid({0, 10}, {0, 10}, {0, 10}, [](int, int, int) { return true; });
  auto boxed = MustBuild(box, ToolSpec{1.0, 0, 0}, false);
  ASSERT_NE(boxed, nullptr);
  EXPECT_EQ(boxed->stats().capsules, 12);
  EXPECT_EQ(boxed->stats().strips, 6);  // the face diagonals (flat: thin strips)
  EXPECT_EQ(boxed->stats().patches, 0);
}

// Rays aimed exactly at seams of a faceted convex part: offset-face corners (v + rho n_f),
// offset-face edges (the strip's boundary line), strip centre lines and patch centres. Each ray
// starts 3 rho away and ends 0.05 rho past the target (length 3.05 rho, blocked: it ends inside
// the inflated part) or 0.05 rho short of it (accessible unless it clips the part elsewhere; the
// brute force decides). Finite lengths matter here: an infinite ray that slipped through a crack
// would still hit the far side.
TEST(CulledScene, RaysAimedAtSeamsOfAConvexPartDoNotLeak) {
  const TriangleMesh mesh = Icosphere(10, 2);  // 320 faces, edges about 2.6, 12 degree dihedrals
  const double r = 4.0;
  auto probe = MustBuild(mesh, ToolSpec{r, 1.0, 0}, false);
  ASSERT_NE(probe, nullptr);
  const double rho = probe->clearance_radius(), offset = probe->centre_offset();
  const InflatedPieces pieces = BuildInflatedPieces(mesh, rho, 20.0 * std::sqrt(3.0), /*two_sided=*/false, false);
  ASSERT_GT(pieces.strips.size(), 0u);
  ASSERT_GT(pieces.patches.size(), 0u);
  ASSERT_EQ(pieces.capsules.size(), 0u);

  // Targets P on the boundary of the inflated part with their outward normals.
  std::vector<std::pair<Vec3, Vec3>> targets;
  for (size_t f = 0; f < mesh.faces.size(); f += 3) {
    const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(f));
    const Face& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const Vec3 &a = mesh.vertices[t[k]], &b = mesh.vertices[t[(k + 1) % 3]];
      targets.push_back({a + n * rho, n});                  // offset-face corner
      targets.push_back({(a + b) * 0.5 + n * rho, n});      // offset-face edge midpoint
      targets.push_back({a * 0.9 + b * 0.1 + n * rho, n});  // offset-face edge near a corner
    }
  }
  for (size_t i = 0; i < pieces.strips.size(); i += 5) {
    const auto& s = pieces.strips[i];
    const Vec3 &a = mesh.vertices[s.a], &b = mesh.vertices[s.b];
    targets.push_back({(a + b) * 0.5 + s.axis * rho, s.axis});  // strip centre line
    targets.push_back({a + s.axis * rho, s.axis});              // strip end: the patch seam
  }
  for (size_t i = 0; i < pieces.patches.size(); i += 3) {
    const auto& p = pieces.patches[i];
    targets.push_back({mesh.vertices[p.v] + p.axis * rho, p.axis});
  }

  std::mt19937_64 rng(777);
  std::normal_distribution<double> gauss;
  for (const double end_shift : {0.05, -0.05}) {
    const double length = 3.0 * rho + end_shift * rho;
    const ToolSpec tool{r, length, 0.0};
    auto culled = MustBuild(mesh, tool, false);
    auto full = MustBuild(mesh, tool, true);
    ASSERT_NE(culled, nullptr);
    ASSERT_NE(full, nullptr);
    const BruteForceAccess reference(mesh, tool);
    int64_t checked = 0, blocked = 0, ties = 0;
    for (const auto& [target, normal] : targets) {
      for (int k = 0; k < 3; ++k) {
        // Incoming direction: -normal tilted randomly up to about 60 degrees.
        Vec3 jitter{gauss(rng), gauss(rng), gauss(rng)};
        jitter = jitter - normal * Dot(jitter, normal);
        const Vec3 d = Normalized(-normal + jitter * (0.6 * k));
        const Vec3 c = target - d * (3.0 * rho);
        // Query: the ball centre c comes from p = c - offset d with normal d.
        const Vec3 p = c - d * offset;
        const Verdict want = reference.Access(p, d, d);
        if (want == Verdict::kTie) {
          ++ties;
          continue;
        }
        ++checked;
        blocked += want == Verdict::kBlocked;
        EXPECT_EQ(culled->Accessible(p, d, d), want == Verdict::kAccessible)
            << "culled: target (" << target.x << ", " << target.y << ", " << target.z << ") shift " << end_shift
            << " k " << k;
        EXPECT_EQ(full->Accessible(p, d, d), want == Verdict::kAccessible) << "full";
      }
    }
    EXPECT_GT(checked, 500);
    EXPECT_LE(ties, checked / 50);
    if (end_shift > 0) {
      EXPECT_EQ(blocked, checked);  // every ray ends inside
    } else {
      EXPECT_LT(blocked, checked / 2);
    }
  }
}

// A dent: one vertex of a fine icosphere pushed inwards makes a concave vertex (its cone points
// into the part) ringed by saddles, and concave edges around it.
TEST(CulledScene, DentedSphereAgreesWithFullCapsulesAndBruteForce) {
  TriangleMesh mesh = Icosphere(20, 3);  // 1280 faces, edges about 2.6
  const Vec3 top = mesh.vertices[0];
  for (Vec3& v : mesh.vertices) {
    const double dist = Norm(v - top);
    if (dist < 7.0) v = v * (1.0 - 0.12 * (1.0 - dist / 7.0));
  }
  std::vector<Query> queries;
  const auto edge_faces = EdgeFaces(mesh);
  const auto sphere = SphereDirections(24);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (Norm(FaceCentroid(mesh, static_cast<int32_t>(f)) - top) > 12.0 && f % 9 != 0) continue;
    for (const Vec3& d : DirectionsFor(mesh, static_cast<int32_t>(f), edge_faces, sphere)) {
      queries.push_back({FaceCentroid(mesh, static_cast<int32_t>(f)), FaceNormal(mesh, static_cast<int32_t>(f)), d});
    }
  }
  for (double r : {1.5, 6.0}) {
    SCOPED_TRACE(r);
    Tally tally;
    CompareScenes(mesh, ToolSpec{r, 0, 0}, queries, 5, &tally);
    ExpectAgreement(tally);
  }
}

// An open, finely tessellated wavy sheet (two-sided: both sides are outside), and an exactly
// flat one (every interior vertex's cone is the normal line +-n).
TEST(CulledScene, OpenSheetsAreTwoSidedAndAgree) {
  for (const double amplitude : {1.5, 0.0}) {
    SCOPED_TRACE(amplitude);
    TriangleMesh mesh;
    const int n = 24;
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        const double x = i, y = j;
        mesh.vertices.push_back({x, y, amplitude * std::sin(0.5 * x) * std::cos(0.4 * y)});
      }
    }
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int32_t v = j * (n + 1) + i;
        mesh.faces.push_back({v, v + 1, v + n + 2});
        mesh.faces.push_back({v, v + n + 2, v + n + 1});
      }
    }
    const ToolSpec tool{3.0, 0, 0};
    auto culled = MustBuild(mesh, tool, false);
    ASSERT_NE(culled, nullptr);
    EXPECT_TRUE(culled->stats().two_sided);
    EXPECT_EQ(culled->stats().capsules, 4 * n);  // the boundary edges
    EXPECT_GT(culled->stats().strips, n * n);
    std::vector<Query> queries;
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const auto edge_faces = EdgeFaces(mesh);
    const auto sphere = SphereDirections(16);
    for (size_t f = 0; f < mesh.faces.size(); f += 5) {
      const int32_t face = static_cast<int32_t>(f);
      const double side = f % 2 == 0 ? 1.0 : -1.0;  // both sides of the open sheet
      for (const Vec3& d : DirectionsFor(mesh, face, edge_faces, sphere)) {
        queries.push_back({FaceCentroid(mesh, face), FaceNormal(mesh, face) * side, d * side});
      }
      queries.push_back(
          {FaceCentroid(mesh, face), FaceNormal(mesh, face) * side, Normalized({unit(rng), unit(rng), unit(rng)})});
    }
    Tally tally;
    CompareScenes(mesh, tool, queries, 9, &tally);
    ExpectAgreement(tally);
  }
}

// Piece geometry alone: points sampled on every strip and patch lie in the inflated part
// (distance rho from the segment / vertex), inside the piece's bounds, and a ray aimed at one
// from outside the full cylinder or sphere finds a hit no later than the point.
TEST(InflatedPieces, SampledPointsAreInBoundsAndFoundByTheirRays) {
  const TriangleMesh mesh = Torus(20, 8, 48, 16);
  const double rho = 3.0;
  for (const bool two_sided : {false, true}) {
    const InflatedPieces pieces = BuildInflatedPieces(mesh, rho, 60.0, two_sided, false);
    ASSERT_GT(pieces.strips.size(), 0u);
    ASSERT_GT(pieces.patches.size(), 0u);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss;
    int64_t rays = 0;
    auto check = [&](const Vec3& x, const Vec3& outward, const Vec3& lo, const Vec3& hi, auto&& intersect) {
      for (int i = 0; i < 3; ++i) {
        EXPECT_GE(x[i], lo[i] - 1e-9);
        EXPECT_LE(x[i], hi[i] + 1e-9);
      }
      Vec3 jitter{gauss(rng), gauss(rng), gauss(rng)};
      const Vec3 d = Normalized(-outward + (jitter - outward * Dot(jitter, outward)) * 0.5);
      const Vec3 o = x - d * (2.5 * rho);
      double t = 0;
      ASSERT_TRUE(intersect(o, d, 0.0, 1e30, &t));
      EXPECT_LE(t, 2.5 * rho + 1e-9);
      ++rays;
    };
    for (size_t i = 0; i < pieces.strips.size(); i += 3) {
      const auto& s = pieces.strips[i];
      const Vec3 &a = mesh.vertices[s.a], &b = mesh.vertices[s.b];
      const Vec3 k = Normalized(b - a), w = Cross(k, s.axis);
      const double alpha = std::acos(s.cos_limit);
      const double phi = (2.0 * unit(rng) - 1.0) * alpha, along = unit(rng);
      const Vec3 u = s.axis * std::cos(phi) + w * std::sin(phi);
      const Vec3 x = a + (b - a) * along + u * rho;
      EXPECT_NEAR(std::sqrt(testing::PointSegmentDistance2(x, a, b)), rho, 1e-9);
      Vec3 lo, hi;
      visibility_internal::StripBounds(pieces, s, &lo, &hi);
      check(x, u, lo, hi, [&](const Vec3& o, const Vec3& d, double t0, double t1, double* t) {
        return visibility_internal::IntersectStrip(pieces, s, o, d, t0, t1, t, nullptr);
      });
    }
    for (size_t i = 0; i < pieces.patches.size(); i += 2) {
      const auto& p = pieces.patches[i];
      const double beta = std::acos(p.cos_limit);
      const Vec3 e1 = AnyOrthogonal(p.axis), e2 = Cross(p.axis, e1);
      const double polar = beta * std::sqrt(unit(rng)), az = 2 * kPi * unit(rng);
      const Vec3 u = p.axis * std::cos(polar) + (e1 * std::cos(az) + e2 * std::sin(az)) * std::sin(polar);
      const Vec3 x = mesh.vertices[p.v] + u * rho;
      Vec3 lo, hi;
      visibility_internal::PatchBounds(pieces, p, &lo, &hi);
      check(x, u, lo, hi, [&](const Vec3& o, const Vec3& d, double t0, double t1, double* t) {
        return visibility_internal::IntersectPatch(pieces, p, o, d, t0, t1, t, nullptr);
      });
    }
    EXPECT_GT(rays, 500);
  }
}

// The groups Embree sees: every strip and patch in exactly one group, in order, at most
// kMaxGroupPieces per group, all of one vertex (a strip's lower vertex, a patch's vertex), and the
// group's float box holds every piece's double box. A shallow fan with 40 spokes gives its apex
// more strips than one group holds.
TEST(InflatedPieces, GroupsHoldEveryPieceOnceWithTheirBoxes) {
  TriangleMesh fan;
  fan.vertices.push_back({0, 0, 1});
  constexpr int kSpokes = 40;
  for (int i = 0; i < kSpokes; ++i) {
    const double phi = 2.0 * kPi * i / kSpokes;
    fan.vertices.push_back({10 * std::cos(phi), 10 * std::sin(phi), 0});
  }
  for (int i = 0; i < kSpokes; ++i) fan.faces.push_back({0, 1 + i, 1 + (i + 1) % kSpokes});
  struct Case {
    TriangleMesh mesh;
    double rho;
    bool two_sided;
  };
  const Case cases[] = {{Torus(20, 8, 48, 16), 3.0, false}, {Icosphere(10, 3), 0.2, false}, {fan, 0.5, true}};
  int64_t split_vertices = 0;
  for (const Case& c : cases) {
    const InflatedPieces pieces = BuildInflatedPieces(c.mesh, c.rho, 60.0, c.two_sided, false);
    ASSERT_GT(pieces.groups.size(), 0u);
    int32_t next_strip = 0, next_patch = 0, last_vertex = -1;
    for (const visibility_internal::PieceGroup& g : pieces.groups) {
      ASSERT_EQ(g.strip_begin, next_strip);
      ASSERT_EQ(g.patch_begin, next_patch);
      ASSERT_LE(g.strip_begin, g.strip_end);
      ASSERT_LE(g.patch_begin, g.patch_end);
      const int32_t size = g.strip_end - g.strip_begin + g.patch_end - g.patch_begin;
      ASSERT_GT(size, 0);
      ASSERT_LE(size, visibility_internal::kMaxGroupPieces);
      next_strip = g.strip_end;
      next_patch = g.patch_end;
      const int32_t v = g.patch_end > g.patch_begin ? pieces.patches[g.patch_begin].v : pieces.strips[g.strip_begin].a;
      EXPECT_GE(v, last_vertex);
      split_vertices += v == last_vertex;
      last_vertex = v;
      auto holds = [&](const Vec3& lo, const Vec3& hi) {
        for (int i = 0; i < 3; ++i) {
          EXPECT_LE(static_cast<double>(g.lo[i]), lo[i]);
          EXPECT_GE(static_cast<double>(g.hi[i]), hi[i]);
        }
      };
      for (int32_t i = g.patch_begin; i < g.patch_end; ++i) {
        EXPECT_EQ(pieces.patches[i].v, v);
        Vec3 lo, hi;
        visibility_internal::PatchBounds(pieces, pieces.patches[i], &lo, &hi);
        holds(lo, hi);
      }
      for (int32_t i = g.strip_begin; i < g.strip_end; ++i) {
        EXPECT_EQ(pieces.strips[i].a, v);
        Vec3 lo, hi;
        visibility_internal::StripBounds(pieces, pieces.strips[i], &lo, &hi);
        holds(lo, hi);
      }
    }
    EXPECT_EQ(next_strip, static_cast<int32_t>(pieces.strips.size()));
    EXPECT_EQ(next_patch, static_cast<int32_t>(pieces.patches.size()));
  }
  EXPECT_GT(split_vertices, 0);  // the fan's apex
}

// The far root: a ray that enters the full cylinder outside the strip and leaves it through the
// strip must hit; one that crosses the cylinder outside the strip both times must not.
TEST(InflatedPieces, StripIsHitAtTheFarRootAndMissedOutsideItsWedge) {
  InflatedPieces pieces;
  pieces.radius = 1.0;
  const visibility_internal::Strip strip{0, 1, {0, 0, 1}, std::cos(0.3), {0, 0, 0}, {10, 0, 0}};
  double t = 0;
  // Upwards from below the axis: enters at z = -1 (outside the wedge), leaves at z = +1 (inside).
  EXPECT_TRUE(visibility_internal::IntersectStrip(pieces, strip, {5, 0, -3}, {0, 0, 1}, 0, 100, &t, nullptr));
  EXPECT_NEAR(t, 4.0, 1e-12);
  // Along y at z = 0: both crossings at u = +-y, 90 degrees off the axis.
  EXPECT_FALSE(visibility_internal::IntersectStrip(pieces, strip, {5, -3, 0}, {0, 1, 0}, 0, 100, &t, nullptr));
  // tfar before the far root, and a start past the segment's end.
  EXPECT_FALSE(visibility_internal::IntersectStrip(pieces, strip, {5, 0, -3}, {0, 0, 1}, 0, 3.9, &t, nullptr));
  EXPECT_FALSE(visibility_internal::IntersectStrip(pieces, strip, {10.5, 0, -3}, {0, 0, 1}, 0, 100, &t, nullptr));
  const visibility_internal::Patch patch{0, {0, 0, 1}, std::cos(0.3), {0, 0, 0}};
  EXPECT_TRUE(visibility_internal::IntersectPatch(pieces, patch, {0, 0, -3}, {0, 0, 1}, 0, 100, &t, nullptr));
  EXPECT_NEAR(t, 4.0, 1e-12);
  EXPECT_FALSE(visibility_internal::IntersectPatch(pieces, patch, {-3, 0, 0}, {1, 0, 0}, 0, 100, &t, nullptr));
}

}  // namespace
}  // namespace sp
