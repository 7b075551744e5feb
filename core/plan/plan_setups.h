// The whole pipeline (docs/ARCHITECTURE.md): Mesh -> SurfaceSamples -> GaussImage -> Accessibility
// -> Duals -> MhpSolution -> SetupPlan. Implements Tang & Liu 2005, §3-5, with coverage put first
// (docs/MHP.md, "What the planner optimises") and the extension of its §6 for K > 2. The
// stages, in order: plan_options (validation), visibility_stage, mhp_stage, direction_search and
// local_refinement, more_setups, plan_report.
#ifndef SETUP_PLANNER_CORE_PLAN_PLAN_SETUPS_H_
#define SETUP_PLANNER_CORE_PLAN_PLAN_SETUPS_H_

#include "absl/status/statusor.h"
#include "core/common/progress.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/plan/plan_options.h"
#include "core/plan/setup_plan.h"

namespace sp {

// Plans options.setups setups (or, with options.auto_setups, the fewest that reach what any
// direction reaches) for `mesh`. Errors: InvalidArgument (options, or a mesh with no valid face),
// Cancelled / DeadlineExceeded from `stop`. `progress` may be null. Deterministic for a given
// mesh, options and seed, whatever the thread count.
absl::StatusOr<SetupPlan> PlanSetups(const LoadedMesh& mesh, const PlanOptions& options, const StopToken& stop = {},
                                     Progress* progress = nullptr);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_PLAN_PLAN_SETUPS_H_
