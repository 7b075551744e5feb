// Stage 7 of the plan: the per-setup report of the chosen directions (faces, area, angles,
// patches, scallop heights, the nearest part axis, the faces only this setup reaches) and the
// alternatives' summaries.
#ifndef SETUP_PLANNER_CORE_PLAN_PLAN_REPORT_H_
#define SETUP_PLANNER_CORE_PLAN_PLAN_REPORT_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/plan/face_assignment.h"
#include "core/plan/setup_plan.h"

namespace sp::plan_internal {

// Fills plan.setups from plan.face_setup for `directions` (frame[k]: a frame direction), each
// setup's nearest axis taken from plan.part_frame. `rows`
// must hold the exact face rows of every direction (for the exclusive faces). Errors: from
// `stop` (polled every few thousand faces; plan.setups is then partial).
absl::Status FillSetups(const LoadedMesh& loaded, const FaceFrame& faces, const PlanOptions& options,
                        const std::vector<Vec3>& directions, const std::vector<uint8_t>& frame,
                        const FaceRowCache& rows, const StopToken& stop, SetupPlan& plan);

PlanAlternative MakeAlternative(const PartFrame& part_frame, const std::vector<Vec3>& directions,
                                const std::vector<uint8_t>& frame, const FaceAssignment& assignment, double total_area);

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_PLAN_REPORT_H_
