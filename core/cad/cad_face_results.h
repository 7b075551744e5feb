// Results per B-rep face (what a CAM user selects: FreeCAD's "Face12"), computed from a plan's
// per-triangle setups and the triangle -> B-rep face map of the CAD reader. A face whose triangles
// went to different setups is reported as split, with its area per setup. Runs after the plan
// stage and never changes the plan.
#ifndef SETUP_PLANNER_CORE_CAD_CAD_FACE_RESULTS_H_
#define SETUP_PLANNER_CORE_CAD_CAD_FACE_RESULTS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

struct CadFaceResult {
  int32_t face = 0;  // 0-based; its name is CadFaceName(face)
  // The setup that machines the face: the only one when not split, else the one with the largest
  // area (lowest index on a tie); -1 when no triangle of the face is assigned.
  int32_t setup = -1;
  bool split = false;                  // triangles in two or more setups
  double area = 0.0;                   // whole face (mesh units^2)
  int64_t triangles = 0;               // triangles of the face, invalid ones included
  std::vector<double> area_per_setup;  // #setups: area of the face's triangles in each setup
  double unassigned_area = 0.0;        // area of its triangles no setup machines
};

// One entry per B-rep face 0..face_count-1, in face order. `face_setup` (#F, a plan's
// face_setup: setup index, -1 unassigned, -2 invalid) and `triangle_face` (#F, 0-based B-rep face
// per triangle) index mesh.faces. InvalidArgument when the lengths differ from #F, a face label is
// outside 0..face_count-1 or a setup index is outside -2..setup_count-1.
absl::StatusOr<std::vector<CadFaceResult>> CadFaceResults(const TriangleMesh& mesh,
                                                          const std::vector<int32_t>& face_setup, int32_t setup_count,
                                                          const std::vector<int32_t>& triangle_face,
                                                          int32_t face_count);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_CAD_FACE_RESULTS_H_
