// The mesh loader's fast paths against plain references: the exact weld (an open-addressing
// table) against a quadratic first-equal-point search, and the validation report (parallel sort
// and edge groups) on one thread against many, on random and degenerate soups.
#include <tbb/task_arena.h>

#include <random>
#include <vector>

#include "core/mesh/build_mesh.h"
#include "core/mesh/mesh_report.h"
#include "core/mesh/part_generators.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

// Points drawn from a small pool (so most repeat), with +0 and -0 both present, and polygons of
// 3 to 6 corners; some corners repeat within a polygon, some points are never used.
PolygonSoup RandomSoup(int points, int polygons, int pool, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vec3> distinct;
  std::uniform_int_distribution<int> coordinate(-2, 2);
  for (int i = 0; i < pool; ++i) {
    distinct.push_back({coordinate(rng) * 0.5, coordinate(rng) * 0.25, coordinate(rng) * 1e-300});
  }
  distinct.push_back({0.0, 0.0, 0.0});
  distinct.push_back({-0.0, 0.0, -0.0});
  PolygonSoup soup;
  std::uniform_int_distribution<size_t> from_pool(0, distinct.size() - 1);
  for (int i = 0; i < points; ++i) soup.points.push_back(distinct[from_pool(rng)]);
  std::uniform_int_distribution<int32_t> corner(0, points - 1);
  for (int k = 0; k < polygons; ++k) {
    std::vector<int32_t> poly(3 + rng() % 4);
    for (int32_t& c : poly) c = corner(rng);
    if (rng() % 10 == 0) poly[1] = poly[0];
    soup.AddPolygon(poly.data(), poly.data() + poly.size());
  }
  return soup;
}

// The weld as specified: point i joins the first point j <= i at the same position (+0 == -0);
// vertices in order of first use; polygons fanned (v0, vk, vk+1).
BuiltMesh ReferenceBuild(const PolygonSoup& soup) {
  std::vector<int32_t> rep(soup.points.size());
  for (size_t i = 0; i < soup.points.size(); ++i) {
    size_t j = 0;
    while (!(soup.points[j].x == soup.points[i].x && soup.points[j].y == soup.points[i].y &&
             soup.points[j].z == soup.points[i].z)) {
      ++j;
    }
    rep[i] = static_cast<int32_t>(j);
  }
  BuiltMesh out;
  std::vector<int32_t> index(soup.points.size(), -1);
  auto vertex = [&](int32_t p) {
    if (index[rep[p]] < 0) {
      index[rep[p]] = static_cast<int32_t>(out.mesh.vertices.size());
      out.mesh.vertices.push_back(soup.points[rep[p]]);
    }
    return index[rep[p]];
  };
  for (int64_t k = 0; k < soup.polygon_count(); ++k) {
    const int64_t begin = soup.polygon_offsets[k], end = soup.polygon_offsets[k + 1];
    const int32_t v0 = vertex(soup.polygon_indices[begin]);
    int32_t prev = vertex(soup.polygon_indices[begin + 1]);
    for (int64_t j = begin + 2; j < end; ++j) {
      const int32_t cur = vertex(soup.polygon_indices[j]);
      out.mesh.faces.push_back({v0, prev, cur});
      out.face_polygon.push_back(k);
      prev = cur;
    }
  }
  return out;
}

TEST(LoadParallel, ExactWeldMatchesTheFirstEqualPoint) {
  for (int trial = 0; trial < 40; ++trial) {
    const int points = 1 + trial * 37;
    const PolygonSoup soup = RandomSoup(points, 1 + trial * 11, 1 + trial % 9 * 20, 100 + trial);
    auto built = BuildTriangleMesh(soup, {}, "soup");
    ASSERT_TRUE(built.ok()) << built.status();
    const BuiltMesh want = ReferenceBuild(soup);
    ASSERT_EQ(built->mesh.vertices.size(), want.mesh.vertices.size()) << trial;
    for (size_t v = 0; v < want.mesh.vertices.size(); ++v) {
      // Bit-exact: the representative's own coordinates, -0 kept as read.
      EXPECT_EQ(std::signbit(built->mesh.vertices[v].x), std::signbit(want.mesh.vertices[v].x)) << trial;
      EXPECT_EQ(built->mesh.vertices[v], want.mesh.vertices[v]) << trial;
    }
    EXPECT_EQ(built->mesh.faces, want.mesh.faces) << trial;
    EXPECT_EQ(built->face_polygon, want.face_polygon) << trial;
  }
}

// Random triangles over few vertices: degenerate, duplicate, non-manifold and inconsistently
// wound faces, large enough for the parallel loops to split.
TriangleMesh RandomMesh(int vertices, int faces, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  TriangleMesh mesh;
  for (int v = 0; v < vertices; ++v) mesh.vertices.push_back({coordinate(rng), coordinate(rng), coordinate(rng)});
  std::uniform_int_distribution<int32_t> pick(0, vertices - 1);
  for (int f = 0; f < faces; ++f) {
    Face t = {pick(rng), pick(rng), pick(rng)};
    if (rng() % 20 == 0) t[2] = t[0];
    if (rng() % 15 == 0 && !mesh.faces.empty()) {
      const Face& o = mesh.faces[rng() % mesh.faces.size()];
      t = {o[2], o[1], o[0]};
    }
    mesh.faces.push_back(t);
  }
  return mesh;
}

void ExpectSameReport(const MeshReport& a, const MeshReport& b, int trial) {
  EXPECT_EQ(a.vertex_count, b.vertex_count) << trial;
  EXPECT_EQ(a.face_count, b.face_count) << trial;
  EXPECT_EQ(a.bbox_min, b.bbox_min) << trial;
  EXPECT_EQ(a.bbox_max, b.bbox_max) << trial;
  EXPECT_EQ(a.surface_area, b.surface_area) << trial;
  EXPECT_EQ(a.degenerate_faces, b.degenerate_faces) << trial;
  EXPECT_EQ(a.duplicate_faces, b.duplicate_faces) << trial;
  EXPECT_EQ(a.boundary_edges, b.boundary_edges) << trial;
  EXPECT_EQ(a.non_manifold_edges, b.non_manifold_edges) << trial;
  EXPECT_EQ(a.inconsistent_edges, b.inconsistent_edges) << trial;
  EXPECT_EQ(a.connected_components, b.connected_components) << trial;
  EXPECT_EQ(a.closed, b.closed) << trial;
  EXPECT_EQ(a.signed_volume, b.signed_volume) << trial;
  EXPECT_EQ(a.faces_reoriented, b.faces_reoriented) << trial;
  EXPECT_EQ(a.flipped_outward, b.flipped_outward) << trial;
}

TEST(LoadParallel, ReportOnOneThreadEqualsTheParallelOne) {
  std::vector<TriangleMesh> meshes;
  for (int trial = 0; trial < 4; ++trial) meshes.push_back(RandomMesh(200 + trial * 3000, 60000, 7 + trial));
  auto sphere = MakePart("sphere", {.resolution = 5});
  ASSERT_TRUE(sphere.ok());
  TriangleMesh inward = *sphere;
  for (Face& f : inward.faces) std::swap(f[1], f[2]);
  meshes.push_back(inward);
  meshes.push_back(TriangleMesh{{{0, 0, 0}}, {{0, 0, 0}}});  // one point-like face
  for (size_t trial = 0; trial < meshes.size(); ++trial) {
    TriangleMesh serial = meshes[trial], parallel = meshes[trial];
    MeshReport one;
    tbb::task_arena single(1);
    single.execute([&] { one = AnalyzeAndOrient(serial); });
    const MeshReport many = AnalyzeAndOrient(parallel);
    ExpectSameReport(one, many, static_cast<int>(trial));
    EXPECT_EQ(serial.faces, parallel.faces) << trial;
  }
}

}  // namespace
}  // namespace sp
