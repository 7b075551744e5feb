#include "core/mesh/vertex_faces.h"

#include <algorithm>
#include <atomic>
#include <memory>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

constexpr size_t kFaceGrain = 16384;
constexpr size_t kVertexGrain = 8192;

}  // namespace

absl::StatusOr<VertexFaces> BuildVertexFaces(const TriangleMesh& mesh, const StopToken& stop) {
  // A counting sort: count each vertex's corners, place them by atomic cursors (in an order that
  // depends on scheduling), then sort each vertex's few faces.
  const size_t vertex_count = mesh.vertices.size();
  auto counts = std::make_unique<std::atomic<int32_t>[]>(vertex_count);
  for (size_t v = 0; v < vertex_count; ++v) counts[v].store(0, std::memory_order_relaxed);
  SP_RETURN_IF_ERROR(ParallelForChunks(mesh.faces.size(), kFaceGrain, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int32_t v = mesh.faces[f][k];
        SP_CHECK(v >= 0 && static_cast<size_t>(v) < vertex_count);
        counts[v].fetch_add(1, std::memory_order_relaxed);
      }
    }
  }));
  VertexFaces out;
  out.offsets.assign(vertex_count + 1, 0);
  for (size_t v = 0; v < vertex_count; ++v) {
    out.offsets[v + 1] = out.offsets[v] + counts[v].load(std::memory_order_relaxed);
    counts[v].store(0, std::memory_order_relaxed);
  }
  out.faces.resize(static_cast<size_t>(out.offsets.back()));
  SP_RETURN_IF_ERROR(ParallelForChunks(mesh.faces.size(), kFaceGrain, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int32_t v = mesh.faces[f][k];
        out.faces[out.offsets[v] + counts[v].fetch_add(1, std::memory_order_relaxed)] = static_cast<int32_t>(f);
      }
    }
  }));
  SP_RETURN_IF_ERROR(ParallelForChunks(vertex_count, kVertexGrain, stop, [&](size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v)
      std::sort(out.faces.begin() + out.offsets[v], out.faces.begin() + out.offsets[v + 1]);
  }));
  return out;
}

}  // namespace sp
