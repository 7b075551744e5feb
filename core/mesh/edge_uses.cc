#include "core/mesh/edge_uses.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <tuple>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

constexpr size_t kFaceGrain = 16384;
constexpr size_t kVertexGrain = 8192;

bool UseLess(const EdgeUse& x, const EdgeUse& y) {
  return std::tie(x.lo, x.hi, x.face, x.forward) < std::tie(y.lo, y.hi, y.face, y.forward);
}

}  // namespace

absl::StatusOr<std::vector<EdgeUse>> SortedEdgeUses(const TriangleMesh& mesh, const std::vector<bool>& include,
                                                    const StopToken& stop) {
  // A counting sort on lo: count each vertex's uses, place them by atomic cursors (in an order
  // that depends on scheduling), then sort each vertex's bucket by the full key, a total order,
  // so the result is the same on any number of threads.
  const size_t vertex_count = mesh.vertices.size();
  auto counts = std::make_unique<std::atomic<int32_t>[]>(vertex_count + 1);
  for (size_t v = 0; v <= vertex_count; ++v) counts[v].store(0, std::memory_order_relaxed);
  auto for_each_use = [&](size_t f, auto&& emit) {
    if (!include.empty() && !include[f]) return;
    const Face& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3];
      SP_CHECK(a >= 0 && static_cast<size_t>(a) < vertex_count);
      if (a != b) emit(std::min(a, b), std::max(a, b), a < b);
    }
  };
  SP_RETURN_IF_ERROR(ParallelForChunks(mesh.faces.size(), kFaceGrain, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      for_each_use(f, [&](int32_t lo, int32_t, bool) { counts[lo + 1].fetch_add(1, std::memory_order_relaxed); });
    }
  }));
  std::vector<int64_t> offsets(vertex_count + 1, 0);
  for (size_t v = 0; v < vertex_count; ++v) offsets[v + 1] = offsets[v] + counts[v + 1].load();
  // The cursors reuse the counts: counts[v] becomes the next free slot of bucket v.
  for (size_t v = 0; v < vertex_count; ++v) counts[v].store(static_cast<int32_t>(0), std::memory_order_relaxed);
  std::vector<EdgeUse> uses(static_cast<size_t>(offsets.back()));
  SP_RETURN_IF_ERROR(ParallelForChunks(mesh.faces.size(), kFaceGrain, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      for_each_use(f, [&](int32_t lo, int32_t hi, bool forward) {
        const int32_t slot = counts[lo].fetch_add(1, std::memory_order_relaxed);
        uses[offsets[lo] + slot] = {lo, hi, static_cast<int32_t>(f), forward};
      });
    }
  }));
  SP_RETURN_IF_ERROR(ParallelForChunks(vertex_count, kVertexGrain, stop, [&](size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) {
      std::sort(uses.begin() + offsets[v], uses.begin() + offsets[v + 1], UseLess);
    }
  }));
  return uses;
}

std::vector<EdgeUse> SortedEdgeUses(const TriangleMesh& mesh, const std::vector<bool>& include) {
  absl::StatusOr<std::vector<EdgeUse>> uses = SortedEdgeUses(mesh, include, StopToken{});
  SP_CHECK(uses.ok());  // a token nobody can stop
  return *std::move(uses);
}

}  // namespace sp
