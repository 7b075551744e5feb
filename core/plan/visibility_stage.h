// Stages 1-3 of the plan (docs/ARCHITECTURE.md): surface samples, the accessibility scene, and the
// visibility map and cone of every sample over the D sampled directions (Tang & Liu 2005, §3.2).
// Makes the scene the later stages share.
#ifndef SETUP_PLANNER_CORE_PLAN_VISIBILITY_STAGE_H_
#define SETUP_PLANNER_CORE_PLAN_VISIBILITY_STAGE_H_

#include "absl/status/status.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/plan/plan_context.h"
#include "core/plan/stage_clock.h"

namespace sp::plan_internal {

// Precondition: ValidatePlanOptions(options, mesh) is OK. Errors: Cancelled / DeadlineExceeded.
absl::StatusOr<PlanScene> RunVisibilityStage(const LoadedMesh& mesh, const PlanOptions& options, const StopToken& stop,
                                             StageClock& clock);

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_VISIBILITY_STAGE_H_
