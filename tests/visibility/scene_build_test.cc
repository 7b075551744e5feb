// The oracle's scene build: the same pieces and tree on one thread as on many, and a
// stopped token ends every step, including Embree's BVH build inside rtcCommitScene.
#include <embree3/rtcore.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <thread>

#include "core/common/stop_token.h"
#include "core/mesh/edge_uses.h"
#include "core/mesh/part_generators.h"
#include "core/sampling/sphere_directions.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/embree_scene.h"
#include "core/visibility/inflated_pieces.h"
#include "core/visibility/support_plane.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

using visibility_internal::BuildInflatedPieces;
using visibility_internal::CommitScene;
using visibility_internal::EmbreeDevice;
using visibility_internal::EmbreeScene;
using visibility_internal::InflatedPieces;
using visibility_internal::VertexBoxTree;

template <typename Array>
bool SameBytes(const Array& a, const Array& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

// A torus (closed, one-sided) with bumps so that edges are convex, concave and sharp.
TriangleMesh BumpyTorus() {
  TriangleMesh mesh = Torus(20, 8, 240, 120);  // 57,600 faces: several parallel ranges
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (v % 17 == 0) mesh.vertices[v] = mesh.vertices[v] * 1.02;
  }
  return mesh;
}

TEST(SceneBuild, PiecesAreTheSameOnOneThreadAsOnMany) {
  TriangleMesh open = BumpyTorus();
  open.faces.resize(open.faces.size() / 2);  // an open sheet: two-sided pieces
  for (const auto& [mesh, two_sided] :
       std::vector<std::pair<TriangleMesh, bool>>{{BumpyTorus(), false}, {open, true}}) {
    for (double radius : {0.3, 2.0}) {
      const InflatedPieces many = BuildInflatedPieces(mesh, radius, 60.0, two_sided, false);
      InflatedPieces one;
      tbb::task_arena(1).execute([&] { one = BuildInflatedPieces(mesh, radius, 60.0, two_sided, false); });
      ASSERT_GT(many.strips.size(), 0u);
      ASSERT_GT(many.patches.size(), 0u);
      EXPECT_TRUE(SameBytes(one.strips, many.strips));
      // Patch has padding after `v`: compared field by field.
      ASSERT_EQ(one.patches.size(), many.patches.size());
      for (size_t i = 0; i < one.patches.size(); ++i) {
        const auto &a = one.patches[i], &b = many.patches[i];
        EXPECT_TRUE(a.v == b.v && a.axis == b.axis && a.cos_limit == b.cos_limit && a.centre == b.centre) << i;
      }
      EXPECT_EQ(one.capsules, many.capsules);
      EXPECT_EQ(one.spheres, many.spheres);
      EXPECT_EQ(one.culled_edges, many.culled_edges);
      EXPECT_EQ(one.culled_vertices, many.culled_vertices);
    }
  }
}

TEST(SceneBuild, VertexTreeAnswersTheSameOnOneThreadAsOnMany) {
  const TriangleMesh mesh = BumpyTorus();
  const VertexBoxTree many(mesh);
  std::unique_ptr<VertexBoxTree> one;
  tbb::task_arena(1).execute([&] { one = std::make_unique<VertexBoxTree>(mesh); });
  EXPECT_EQ(one->capped_node_count(), many.capped_node_count());
  int agree = 0, below = 0;
  for (size_t f = 0; f < mesh.faces.size(); f += 37) {
    const Vec3 p = FaceCentroid(mesh, static_cast<int32_t>(f)), n = FaceNormal(mesh, static_cast<int32_t>(f));
    for (double tau : {0.0, 0.05, 1.0}) {
      const bool a = many.AllBelow(p, n, tau), b = one->AllBelow(p, n, tau);
      agree += a == b;
      below += a;
      EXPECT_EQ(a, b) << "face " << f << " tau " << tau;
    }
  }
  EXPECT_GT(below, 0);
  EXPECT_GT(agree, 0);
}

TEST(SceneBuild, AStoppedTokenEndsEveryStep) {
  const TriangleMesh mesh = BumpyTorus();
  for (bool expire : {false, true}) {
    StopToken stop;
    if (expire) {
      stop.SetDeadline(StopToken::Clock::now() - std::chrono::seconds(1));
    } else {
      stop.RequestStop();
    }
    const absl::StatusCode code = expire ? absl::StatusCode::kDeadlineExceeded : absl::StatusCode::kCancelled;
    EXPECT_EQ(BuildInflatedPieces(mesh, SortedEdgeUses(mesh), 1.0, 60.0, false, false, stop).status().code(), code);
    EXPECT_EQ(VertexBoxTree::Create(mesh, stop).status().code(), code);
    EmbreeDevice device;
    EmbreeScene scene(device.get());
    visibility_internal::InflatedCounts counts;
    EXPECT_EQ(visibility_internal::AttachInflated(device, &scene, mesh, SortedEdgeUses(mesh), 1.0, 60.0, false, false,
                                                  stop, &counts)
                  .code(),
              code);
    EXPECT_EQ(CommitScene(device, scene.get(), stop, "test").code(), code);
    EXPECT_EQ(AccessibilityOracle::Build(mesh, ToolSpec{1.0, 0, 0}, {}, stop).status().code(), code);
  }
}

// Embree polls the token through the build's progress monitor: a cancel while rtcCommitScene
// builds the BVH of a large triangle soup makes it return CANCELLED. The commit of 400,000
// random triangles on one thread takes far longer than the cancel's 2 ms delay; should the
// commit win the race anyway, the attempt is repeated (never more than 3 times).
TEST(SceneBuild, ACancelDuringTheEmbreeCommitEndsIt) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 100.0), small(-0.5, 0.5);
  TriangleMesh soup;
  for (int f = 0; f < 400000; ++f) {
    const Vec3 c{u(rng), u(rng), u(rng)};
    const int32_t base = static_cast<int32_t>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(c + Vec3{small(rng), small(rng), small(rng)});
    soup.faces.push_back({base, base + 1, base + 2});
  }
  bool cancelled_inside = false;
  for (int attempt = 0; attempt < 3 && !cancelled_inside; ++attempt) {
    EmbreeDevice device;
    EmbreeScene scene(device.get());
    ASSERT_TRUE(visibility_internal::AttachPlainTriangles(device.get(), scene.get(), soup));
    StopToken stop;
    std::atomic<bool> started{false};
    std::chrono::steady_clock::time_point cancel_time;
    std::thread canceller([&] {
      while (!started.load()) std::this_thread::yield();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      cancel_time = std::chrono::steady_clock::now();
      stop.RequestStop();
    });
    absl::Status status;
    tbb::task_arena(1).execute([&] {
      started.store(true);
      status = CommitScene(device, scene.get(), stop, "test");
    });
    const auto end = std::chrono::steady_clock::now();
    canceller.join();
    if (end < cancel_time) {
      EXPECT_TRUE(status.ok()) << status;  // the commit finished first
      continue;
    }
    EXPECT_EQ(status.code(), absl::StatusCode::kCancelled) << status;
    cancelled_inside = status.code() == absl::StatusCode::kCancelled;
    std::printf("commit of %zu triangles cancelled; returned %.2f ms after the cancel\n", soup.faces.size(),
                std::chrono::duration<double, std::milli>(end - cancel_time).count());
  }
  EXPECT_TRUE(cancelled_inside);
}

}  // namespace
}  // namespace sp
