// The faces around each vertex of a triangle mesh, as one compressed table (vertex -> faces):
// the per-vertex adjacency the inflated scene's vertex pieces (core/visibility/inflated_pieces.cc)
// walk, built in parallel and independent of scheduling.
#ifndef SETUP_PLANNER_CORE_MESH_VERTEX_FACES_H_
#define SETUP_PLANNER_CORE_MESH_VERTEX_FACES_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

// faces[offsets[v], offsets[v + 1]) are the faces with a corner at v, in increasing order, a face
// listed once per corner (a face with a repeated vertex twice). offsets has #V + 1 entries.
struct VertexFaces {
  std::vector<int64_t> offsets;
  std::vector<int32_t> faces;
};

// Face indices must lie in [0, #V) (checked). O(#F + #V) in parallel with oneTBB. Errors:
// Cancelled / DeadlineExceeded from `stop`.
absl::StatusOr<VertexFaces> BuildVertexFaces(const TriangleMesh& mesh, const StopToken& stop);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_VERTEX_FACES_H_
