// Assignment of every face to a setup by exact accessibility checks along the chosen directions
// (the definition of docs/ACCESSIBILITY.md at the face centroid): reachable from several setups ->
// the one whose direction is closest to the face normal; from one -> that one; from none ->
// unassigned. Also the served quality Q of the plan stage. Used by plan_setups.cc.
#ifndef SETUP_PLANNER_CORE_PLAN_FACE_ASSIGNMENT_H_
#define SETUP_PLANNER_CORE_PLAN_FACE_ASSIGNMENT_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"
#include "core/visibility/accessibility_oracle.h"

namespace sp {

// Per-face data the assignment needs, computed once per plan.
struct FaceFrame {
  std::vector<Vec3> centroids;  // #F
  std::vector<Vec3> normals;    // #F unit outward normals (zero for invalid faces)
  std::vector<double> areas;    // #F (0 for invalid faces)
  std::vector<bool> valid;      // #F
};
FaceFrame MakeFaceFrame(const TriangleMesh& mesh, const std::vector<bool>& valid);

struct FaceAssignment {
  std::vector<int32_t> face_setup;  // #F: setup index, -1 unassigned, -2 invalid
  double served_quality = 0.0;      // Q = sum of area * (N_setup . n) over assigned faces
  double assigned_area = 0.0;
  int64_t rays = 0;  // accessibility queries made
};

// Exact per-face rows already computed (rows[k][f] for directions[k]), so that a second
// assignment re-checks only the directions that changed (the refinement usually moves one).
// Directions are matched exactly (bitwise equal vectors).
struct FaceRowCache {
  std::vector<Vec3> directions;
  std::vector<std::vector<uint8_t>> rows;  // #directions x #F
};

// Adds to `cache` the rows of the directions it lacks, traced in one pass (each face's start
// ball checked once for all of them); `*rays` is increased by the rays traced.
// Errors: InvalidArgument for a zero or non-finite direction; Cancelled/DeadlineExceeded.
absl::Status FillFaceRows(const FaceFrame& faces, const AccessibilityOracle& oracle,
                          const std::vector<Vec3>& directions, const StopToken& stop, FaceRowCache* cache,
                          int64_t* rays);

// Checks every valid face against every direction (#K unit vectors). Ties in N . n go to the
// lower setup index. With `cache`, rows found there are reused and the new ones are added to it
// (the answer is the same either way; `rays` counts only the queries made now).
// Errors: Cancelled/DeadlineExceeded from `stop`.
absl::StatusOr<FaceAssignment> AssignFaces(const FaceFrame& faces, const AccessibilityOracle& oracle,
                                           const std::vector<Vec3>& directions, const StopToken& stop,
                                           FaceRowCache* cache = nullptr);

// For the faces listed, whether any of `directions` (#D unit vectors) reaches the face centroid.
// out[i] corresponds to face_ids[i]. Errors: Cancelled/DeadlineExceeded.
absl::StatusOr<std::vector<uint8_t>> ReachableFromAny(const FaceFrame& faces, const AccessibilityOracle& oracle,
                                                      const std::vector<int32_t>& face_ids,
                                                      const std::vector<Vec3>& directions, const StopToken& stop,
                                                      int64_t* rays);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_PLAN_FACE_ASSIGNMENT_H_
