// The parallel adjacency tables (edge_uses.h, vertex_faces.h) against plain serial references on
// random meshes with repeated vertices, duplicate faces and unreferenced vertices; the same on one
// thread as on many; and a stopped token.
#include <tbb/task_arena.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

#include "core/common/stop_token.h"
#include "core/mesh/edge_uses.h"
#include "core/mesh/part_generators.h"
#include "core/mesh/vertex_faces.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

// A soup of `faces` triangles over `vertices` vertices, about a tenth with a repeated index
// (some all three) and some faces repeated.
TriangleMesh RandomMesh(int vertices, int faces, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int32_t> pick(0, vertices - 1);
  TriangleMesh mesh;
  for (int v = 0; v < vertices; ++v) mesh.vertices.push_back({double(v), double(v % 7), double(v % 3)});
  for (int f = 0; f < faces; ++f) {
    Face t = {pick(rng), pick(rng), pick(rng)};
    if (rng() % 10 == 0) t[1] = t[0];
    if (rng() % 40 == 0) t[2] = t[1] = t[0];
    if (rng() % 20 == 0 && !mesh.faces.empty()) t = mesh.faces[rng() % mesh.faces.size()];
    mesh.faces.push_back(t);
  }
  return mesh;
}

std::vector<EdgeUse> ReferenceUses(const TriangleMesh& mesh, const std::vector<bool>& include) {
  std::vector<EdgeUse> uses;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!include.empty() && !include[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const int32_t a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      if (a != b) uses.push_back({std::min(a, b), std::max(a, b), static_cast<int32_t>(f), a < b});
    }
  }
  std::stable_sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.lo, x.hi, x.face, x.forward) < std::tie(y.lo, y.hi, y.face, y.forward);
  });
  return uses;
}

void ExpectSameUses(const std::vector<EdgeUse>& a, const std::vector<EdgeUse>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::tie(a[i].lo, a[i].hi, a[i].face, a[i].forward), std::tie(b[i].lo, b[i].hi, b[i].face, b[i].forward))
        << i;
  }
}

TEST(SortedEdgeUses, MatchesASerialSortOnRandomDamagedMeshes) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    // Few vertices: many non-manifold edges; many: mostly boundary edges; big: several chunks.
    for (const auto& [v, f] : std::vector<std::pair<int, int>>{{5, 40}, {300, 500}, {20000, 90000}}) {
      const TriangleMesh mesh = RandomMesh(v, f, seed);
      ExpectSameUses(SortedEdgeUses(mesh), ReferenceUses(mesh, {}));
      std::vector<bool> include(mesh.faces.size());
      for (size_t i = 0; i < include.size(); ++i) include[i] = (i * 7 + seed) % 3 != 0;
      ExpectSameUses(SortedEdgeUses(mesh, include), ReferenceUses(mesh, include));
    }
  }
}

TEST(SortedEdgeUses, SameOnOneThreadAsOnMany) {
  const TriangleMesh mesh = Torus(20, 8, 300, 150);  // 90,000 faces
  const std::vector<EdgeUse> many = SortedEdgeUses(mesh);
  std::vector<EdgeUse> one;
  tbb::task_arena(1).execute([&] { one = SortedEdgeUses(mesh); });
  ExpectSameUses(one, many);
}

TEST(VertexFaces, MatchesASerialLoopOnRandomDamagedMeshes) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const TriangleMesh mesh = RandomMesh(3000, 40000, seed);
    std::vector<std::vector<int32_t>> reference(mesh.vertices.size());
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      for (int k = 0; k < 3; ++k) reference[mesh.faces[f][k]].push_back(static_cast<int32_t>(f));
    }
    VertexFaces table;
    tbb::task_arena(seed % 2 == 0 ? 1 : tbb::task_arena::automatic).execute([&] {
      auto built = BuildVertexFaces(mesh, StopToken{});
      ASSERT_TRUE(built.ok()) << built.status();
      table = *std::move(built);
    });
    ASSERT_EQ(table.offsets.size(), mesh.vertices.size() + 1);
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      const std::vector<int32_t> got(table.faces.begin() + table.offsets[v],
                                     table.faces.begin() + table.offsets[v + 1]);
      EXPECT_EQ(got, reference[v]) << "vertex " << v;
    }
  }
}

TEST(AdjacencyTables, AStoppedTokenEndsTheBuild) {
  const TriangleMesh mesh = Torus(20, 8, 100, 50);
  StopToken cancelled;
  cancelled.RequestStop();
  EXPECT_EQ(SortedEdgeUses(mesh, {}, cancelled).status().code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(BuildVertexFaces(mesh, cancelled).status().code(), absl::StatusCode::kCancelled);
  StopToken expired;
  expired.SetDeadline(StopToken::Clock::now() - std::chrono::seconds(1));
  EXPECT_EQ(SortedEdgeUses(mesh, {}, expired).status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_EQ(BuildVertexFaces(mesh, expired).status().code(), absl::StatusCode::kDeadlineExceeded);
}

}  // namespace
}  // namespace sp
