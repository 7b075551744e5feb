// Validation report and orientation repair.
#include "core/mesh/mesh_report.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "core/common/angles.h"
#include "core/mesh/load_mesh.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "gtest/gtest.h"
#include "tests/mesh/test_files.h"

namespace sp {
namespace {

TriangleMesh Box() {
  auto box = MakePart("box", {.resolution = 1});
  EXPECT_TRUE(box.ok());
  return *box;
}

TEST(MeshReport, BoxAreaAndVolumeMatchTheFormulas) {
  TriangleMesh box = Box();
  const MeshReport r = AnalyzeAndOrient(box);
  EXPECT_NEAR(r.surface_area, 2 * (40 * 30 + 30 * 20 + 40 * 20), 1e-9);
  EXPECT_NEAR(r.signed_volume, 40 * 30 * 20, 1e-9);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.connected_components, 1);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_FALSE(r.flipped_outward);
  EXPECT_NEAR(r.bbox_diagonal, std::sqrt(40.0 * 40 + 30 * 30 + 20 * 20), 1e-12);
}

TEST(MeshReport, SphereAreaAndVolumeApproachTheFormulasFromBelow) {
  double previous_error = 1e9;
  for (int res = 1; res <= 4; ++res) {
    auto sphere = MakePart("sphere", {.resolution = res});
    ASSERT_TRUE(sphere.ok());
    const MeshReport r = AnalyzeAndOrient(*sphere);
    const double area = 4 * kPi * 20 * 20, volume = 4.0 / 3.0 * kPi * 20 * 20 * 20;
    EXPECT_LT(r.surface_area, area);  // inscribed polyhedron
    EXPECT_LT(r.signed_volume, volume);
    const double error = (area - r.surface_area) / area;
    EXPECT_LT(error, previous_error / 3.0) << "resolution " << res;  // converges ~4x per level
    previous_error = error;
    EXPECT_LT((volume - r.signed_volume) / volume, 0.1);
  }
  EXPECT_LT(previous_error, 2e-3);
}

TEST(MeshReport, InwardWoundClosedMeshIsFlippedOutward) {
  TriangleMesh box = Box();
  for (Face& f : box.faces) std::swap(f[1], f[2]);
  const TriangleMesh inverted = box;
  const MeshReport r = AnalyzeAndOrient(box);
  EXPECT_TRUE(r.flipped_outward);
  EXPECT_NEAR(r.signed_volume, 24000, 1e-9);
  ASSERT_EQ(box.faces.size(), inverted.faces.size());  // faces keep their index
  for (size_t f = 0; f < box.faces.size(); ++f) {
    EXPECT_EQ(box.faces[f][0], inverted.faces[f][0]);
    EXPECT_EQ(box.faces[f][1], inverted.faces[f][2]);
  }
}

TEST(MeshReport, SingleReversedFaceIsMadeConsistent) {
  TriangleMesh box = Box();
  std::swap(box.faces[5][1], box.faces[5][2]);
  const MeshReport r = AnalyzeAndOrient(box);
  EXPECT_EQ(r.inconsistent_edges, 3);
  EXPECT_EQ(r.faces_reoriented, 1);
  EXPECT_NEAR(r.signed_volume, 24000, 1e-9);
  MeshReport again = AnalyzeAndOrient(box);
  EXPECT_EQ(again.inconsistent_edges, 0);
}

TEST(MeshReport, WithoutRepairOrientationIsLeftAsRead) {
  TriangleMesh box = Box();
  for (Face& f : box.faces) std::swap(f[1], f[2]);
  const MeshReport r = AnalyzeAndOrient(box, {.repair = false});
  EXPECT_FALSE(r.flipped_outward);
  EXPECT_NEAR(r.signed_volume, -24000, 1e-9);
}

TEST(MeshReport, DegenerateAndDuplicateFacesAreListedAndExcluded) {
  TriangleMesh box = Box();
  const int32_t n = static_cast<int32_t>(box.faces.size());
  box.faces.push_back(box.faces[0]);                                         // duplicate, same winding
  box.faces.push_back({box.faces[1][2], box.faces[1][1], box.faces[1][0]});  // duplicate, reversed
  box.faces.push_back({0, 0, 1});                                            // repeated vertex
  box.vertices.push_back((box.vertices[0] + box.vertices[1]) * 0.5);
  box.faces.push_back({0, 1, static_cast<int32_t>(box.vertices.size() - 1)});  // zero area
  const MeshReport r = AnalyzeAndOrient(box);
  EXPECT_EQ(r.duplicate_faces, (std::vector<int32_t>{n, n + 1}));
  EXPECT_EQ(r.degenerate_faces, (std::vector<int32_t>{n + 2, n + 3}));
  EXPECT_NEAR(r.surface_area, 5200, 1e-9);
  EXPECT_TRUE(r.closed);
  const auto valid = ValidFaceMask(r);
  EXPECT_EQ(std::count(valid.begin(), valid.end(), false), 4);
}

TEST(MeshReport, OpenAndNonManifoldMeshesAreReported) {
  TriangleMesh box = Box();
  box.faces.pop_back();
  MeshReport open = AnalyzeAndOrient(box);
  EXPECT_FALSE(open.closed);
  EXPECT_EQ(open.boundary_edges, 3);

  TriangleMesh fin = Box();
  // A fin: a new triangle on an existing edge makes that edge non-manifold.
  const Face e = fin.faces[0];
  fin.vertices.push_back({-10, -10, -10});
  fin.faces.push_back({e[0], e[1], static_cast<int32_t>(fin.vertices.size() - 1)});
  MeshReport nm = AnalyzeAndOrient(fin);
  EXPECT_EQ(nm.non_manifold_edges, 1);
  EXPECT_FALSE(nm.closed);
}

// Reference counts with ordered maps, straight from the definitions.
struct ReferenceCounts {
  int64_t boundary = 0, non_manifold = 0, inconsistent = 0, components = 0;
  std::vector<int32_t> duplicates;
};

ReferenceCounts Reference(const TriangleMesh& mesh) {
  ReferenceCounts out;
  std::map<std::array<int32_t, 3>, int32_t> first;
  std::vector<bool> valid(mesh.faces.size(), true);
  for (int32_t f = 0; f < static_cast<int32_t>(mesh.faces.size()); ++f) {
    std::array<int32_t, 3> s = mesh.faces[f];
    std::sort(s.begin(), s.end());
    if (!first.emplace(s, f).second) {
      out.duplicates.push_back(f);
      valid[f] = false;
    }
  }
  std::map<std::pair<int32_t, int32_t>, std::vector<std::pair<int32_t, bool>>> edges;
  for (int32_t f = 0; f < static_cast<int32_t>(mesh.faces.size()); ++f) {
    if (!valid[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const int32_t a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      edges[std::minmax(a, b)].push_back({f, a < b});
    }
  }
  std::vector<int32_t> parent(mesh.faces.size());
  for (size_t f = 0; f < parent.size(); ++f) parent[f] = static_cast<int32_t>(f);
  std::function<int32_t(int32_t)> find = [&](int32_t f) { return parent[f] == f ? f : parent[f] = find(parent[f]); };
  for (const auto& [key, uses] : edges) {
    out.boundary += uses.size() == 1;
    out.non_manifold += uses.size() > 2;
    out.inconsistent += uses.size() == 2 && uses[0].second == uses[1].second;
    for (const auto& u : uses) parent[find(u.first)] = find(uses[0].first);
  }
  std::set<int32_t> roots;
  for (size_t f = 0; f < parent.size(); ++f) {
    if (valid[f]) roots.insert(find(static_cast<int32_t>(f)));
  }
  out.components = static_cast<int64_t>(roots.size());
  return out;
}

TEST(MeshReport, CountsMatchAMapBasedReferenceOnDamagedSpheres) {
  auto sphere = MakePart("sphere", {.resolution = 2});
  ASSERT_TRUE(sphere.ok());
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    TriangleMesh mesh = *sphere;
    std::uniform_int_distribution<size_t> pick(0, mesh.faces.size() - 1);
    // Flip some faces, duplicate some (in another vertex order), delete some, add a fin.
    for (int i = 0; i < trial % 7; ++i) {
      Face& f = mesh.faces[pick(rng)];
      std::swap(f[1], f[2]);
    }
    for (int i = 0; i < trial % 3; ++i) {
      const Face f = mesh.faces[pick(rng)];
      mesh.faces.push_back({f[1], f[2], f[0]});
    }
    for (int i = 0; i < trial % 4; ++i) mesh.faces.erase(mesh.faces.begin() + static_cast<std::ptrdiff_t>(pick(rng)));
    if (trial % 5 == 0) {
      const Face e = mesh.faces[pick(rng)];
      mesh.vertices.push_back({0, 0, 0});
      mesh.faces.push_back({e[0], e[1], static_cast<int32_t>(mesh.vertices.size() - 1)});
    }
    const ReferenceCounts want = Reference(mesh);
    TriangleMesh as_read = mesh;
    const MeshReport r = AnalyzeAndOrient(as_read, {.repair = false});
    EXPECT_EQ(r.boundary_edges, want.boundary) << trial;
    EXPECT_EQ(r.non_manifold_edges, want.non_manifold) << trial;
    EXPECT_EQ(r.inconsistent_edges, want.inconsistent) << trial;
    EXPECT_EQ(r.connected_components, want.components) << trial;
    EXPECT_EQ(r.duplicate_faces, want.duplicates) << trial;
    // After repair the orientable remainder is consistent (a fin's edge is non-manifold and
    // does not count).
    TriangleMesh repaired = mesh;
    AnalyzeAndOrient(repaired);
    TriangleMesh again = repaired;
    EXPECT_EQ(AnalyzeAndOrient(again, {.repair = false}).inconsistent_edges, 0) << trial;
  }
}

TEST(MeshReport, ComponentsAreCounted) {
  TriangleMesh two = Box();
  const TriangleMesh other = Box();
  const int32_t offset = static_cast<int32_t>(two.vertices.size());
  for (const Vec3& v : other.vertices) two.vertices.push_back(v + Vec3{100, 0, 0});
  for (const Face& f : other.faces) two.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const MeshReport r = AnalyzeAndOrient(two);
  EXPECT_EQ(r.connected_components, 2);
  EXPECT_NEAR(r.signed_volume, 48000, 1e-9);
}

// The CAD parts in examples/ have hairline cracks: open as read, closed with a 1e-6 weld.
TEST(MeshReport, WeldToleranceClosesTheExamplePartsCracks) {
  for (const auto& [name, boundary] :
       {std::pair<std::string, int64_t>{"block_featuretype.stl", 576}, {"bracket_idler_riser.stl", 44}}) {
    auto raw = LoadMeshFile(testing::ExamplePath(name));
    ASSERT_TRUE(raw.ok()) << raw.status();
    EXPECT_EQ(raw->report.boundary_edges, boundary) << name;
    EXPECT_FALSE(raw->report.closed) << name;
    LoadOptions options;
    options.weld.relative_tolerance = 1e-6;
    auto welded = LoadMeshFile(testing::ExamplePath(name), options);
    ASSERT_TRUE(welded.ok()) << welded.status();
    EXPECT_TRUE(welded->report.closed) << name;
    EXPECT_EQ(welded->report.boundary_edges, 0) << name;
    EXPECT_GT(welded->report.signed_volume, 0) << name;
    EXPECT_EQ(welded->report.face_count, raw->report.face_count) << name;  // no face lost
    EXPECT_LT(welded->report.vertex_count, raw->report.vertex_count) << name;
  }
}

TEST(MeshReport, ExactWeldMergesOnlyIdenticalPoints) {
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-9, 0, 0}, {-0.0, 0, 0}};
  const int32_t a[3] = {0, 1, 2}, b[3] = {3, 4, 2};
  soup.AddPolygon(a, a + 3);
  soup.AddPolygon(b, b + 3);
  auto exact = BuildTriangleMesh(soup, {}, "soup");
  ASSERT_TRUE(exact.ok());
  EXPECT_EQ(exact->mesh.vertices.size(), 4u);  // -0 merges with +0, 1e-9 stays apart
  auto loose = BuildTriangleMesh(soup, {.relative_tolerance = 1e-6}, "soup");
  ASSERT_TRUE(loose.ok());
  EXPECT_EQ(loose->mesh.vertices.size(), 3u);
  EXPECT_FALSE(BuildTriangleMesh(soup, {.relative_tolerance = -1}, "soup").ok());
}

}  // namespace
}  // namespace sp
