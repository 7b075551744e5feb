// Mesh validation and orientation repair (Mesh stage). Faces are never dropped or reordered:
// face i stays triangle i of the input; repair only reverses the winding of whole faces.
#ifndef SETUP_PLANNER_CORE_MESH_MESH_REPORT_H_
#define SETUP_PLANNER_CORE_MESH_MESH_REPORT_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

struct MeshReport {
  int64_t vertex_count = 0;
  int64_t face_count = 0;
  Vec3 bbox_min, bbox_max;
  double bbox_diagonal = 0.0;
  double surface_area = 0.0;
  // Faces with a repeated vertex or area <= kDegenerateRelativeArea * diagonal^2.
  std::vector<int32_t> degenerate_faces;
  // Faces with the same three vertices as an earlier face (in any order); the earlier one stays.
  std::vector<int32_t> duplicate_faces;
  int64_t boundary_edges = 0;        // edges of exactly one valid face
  int64_t non_manifold_edges = 0;    // edges of three or more valid faces
  int64_t inconsistent_edges = 0;    // two faces traverse the edge the same way (as read)
  int64_t connected_components = 0;  // edge-connected components of valid faces
  bool closed = false;               // no boundary and no non-manifold edge
  double signed_volume = 0.0;        // after repair; > 0 for a closed outward mesh
  int64_t faces_reoriented = 0;      // windings reversed to make components consistent
  bool flipped_outward = false;      // the whole mesh was inverted to face outward
};

inline constexpr double kDegenerateRelativeArea = 1e-14;

struct OrientOptions {
  // Make each component consistently oriented (walk across manifold edges from its first face),
  // then, when the mesh is closed, reverse everything if the signed volume is negative.
  bool repair = true;
};

// Analyses `mesh`, repairing its orientation in place when options.repair is set.
// #F of the report's face lists are indices into mesh.faces.
MeshReport AnalyzeAndOrient(TriangleMesh& mesh, const OrientOptions& options = {});
// The same, polling `stop` every 65,536 faces: its Cancelled / DeadlineExceeded status once it
// fires (`mesh` may then be partly reoriented).
absl::StatusOr<MeshReport> AnalyzeAndOrient(TriangleMesh& mesh, const OrientOptions& options, const StopToken& stop);

// True for faces that later stages can use (not degenerate, not a duplicate); #F entries.
std::vector<bool> ValidFaceMask(const MeshReport& report);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_MESH_REPORT_H_
