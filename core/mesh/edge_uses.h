// The undirected edges of a triangle mesh as one sorted array of face uses: the adjacency that
// the validation report (mesh_report.cc), the plan's patches (core/plan/setup_geometry.cc) and
// the inflated scene's edge pieces (core/visibility/inflated_pieces.cc) walk. A sorted array
// instead of a hash map of vectors: at a million faces the map cost seconds.
#ifndef SETUP_PLANNER_CORE_MESH_EDGE_USES_H_
#define SETUP_PLANNER_CORE_MESH_EDGE_USES_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

// One face's use of the undirected edge {lo, hi}, lo < hi.
struct EdgeUse {
  int32_t lo;
  int32_t hi;
  int32_t face;
  bool forward;  // the face traverses lo -> hi
};

// Every edge (a, b) with a != b of the faces f with include[f] (every face when `include` is
// empty), sorted by (lo, hi, face, forward): the uses of an edge are contiguous and in face order
// (a face with a repeated vertex may use one edge twice, backward first). Face indices must lie in
// [0, #V). O(#F + #V) work plus a sort of each vertex's few uses, in parallel with oneTBB; the
// result does not depend on scheduling. Errors: Cancelled / DeadlineExceeded from `stop`.
absl::StatusOr<std::vector<EdgeUse>> SortedEdgeUses(const TriangleMesh& mesh, const std::vector<bool>& include,
                                                    const StopToken& stop);
// The same without a stop token.
std::vector<EdgeUse> SortedEdgeUses(const TriangleMesh& mesh, const std::vector<bool>& include = {});

// One past the last use of the edge of uses[begin] (begin < uses.size()).
inline size_t EdgeGroupEnd(const std::vector<EdgeUse>& uses, size_t begin) {
  size_t end = begin + 1;
  while (end < uses.size() && uses[end].lo == uses[begin].lo && uses[end].hi == uses[begin].hi) ++end;
  return end;
}

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_EDGE_USES_H_
