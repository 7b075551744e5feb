// Per-setup geometry of the result (Tang & Liu 2005, §1: a setup is a direction N the part is turned to
// face the spindle): the rotation that brings N onto the machine's +Z, edge-connected patches of a
// setup's faces, and the ball-end scallop height for a stepover. Used by plan_setups.cc.
#ifndef SETUP_PLANNER_CORE_PLAN_SETUP_GEOMETRY_H_
#define SETUP_PLANNER_CORE_PLAN_SETUP_GEOMETRY_H_

#include <array>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"
#include "core/plan/setup_plan.h"

namespace sp {

// Row-major rotation R with R * direction = (0, 0, 1): the smallest rotation (about
// direction x Z); for direction = -Z a half turn about +X. `direction` must be unit.
std::array<double, 9> RotationToPlusZ(const Vec3& direction);
// Unit quaternion (w, x, y, z) of a proper rotation matrix (row-major).
std::array<double, 4> QuaternionFromRotation(const std::array<double, 9>& r);
Vec3 Rotate(const std::array<double, 9>& r, const Vec3& v);

// For each setup s < setup_count: the edge-connected components of the faces f with
// face_setup[f] == s, largest area first (ties: smallest first face). Faces are connected when they
// share an undirected edge. `face_area` and `face_setup` have #F entries; faces with a setup
// outside 0..setup_count-1 (unassigned, invalid) belong to no patch. O(#F log #F).
// Errors: from `stop` (polled every few thousand faces and edges).
absl::StatusOr<std::vector<std::vector<Patch>>> SetupPatches(const TriangleMesh& mesh,
                                                             const std::vector<double>& face_area,
                                                             const std::vector<int32_t>& face_setup,
                                                             int32_t setup_count, const StopToken& stop);
// The same without a stop token.
std::vector<std::vector<Patch>> SetupPatches(const TriangleMesh& mesh, const std::vector<double>& face_area,
                                             const std::vector<int32_t>& face_setup, int32_t setup_count);

// Scallop (cusp) height of a ball-end tool of radius r > 0 with stepover s >= 0 on a surface whose
// normal is at angle theta from the tool axis: h = r - sqrt(r^2 - (s / (2 cos theta))^2).
// When s / (2 cos theta) >= r (grazing faces, or a stepover wider than the ball) the formula has no
// real value and the full radius r is returned: the stepover leaves uncut ridges as tall as the ball.
double ScallopHeight(double tool_radius, double stepover, double cos_theta);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_PLAN_SETUP_GEOMETRY_H_
