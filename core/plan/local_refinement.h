// Part of stage 5 of the plan: the local refinement of chosen directions on the sphere, which
// raises the sample-level Q without lowering the served weight (coverage stays first). The
// planner keeps its answer only when the exact face-level check agrees (plan_setups.cc).
#ifndef SETUP_PLANNER_CORE_PLAN_LOCAL_REFINEMENT_H_
#define SETUP_PLANNER_CORE_PLAN_LOCAL_REFINEMENT_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/plan/plan_context.h"
#include "core/plan/stage_clock.h"

namespace sp::plan_internal {

// Pattern search: tilt one direction at a time by 4, 2, 1, 0.5 degrees in six azimuths and keep
// the best of the six when the sample-level Q rises and the served weight does not fall (at most
// 48 trial directions). `service` holds the rows of `directions`. Returns the refined directions
// (`directions` when no tilt helps). Errors: from `stop`.
absl::StatusOr<std::vector<Vec3>> RefineDirections(const PlanScene& ctx, PlanCache& cache, std::vector<Vec3> directions,
                                                   SampleService service, const StopToken& stop, StageClock& clock);

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_LOCAL_REFINEMENT_H_
