// The order in which the planner ranks candidate plans (docs/MHP.md, "What the planner
// optimises"), shared by the sample-level search and the exact face-level choice: coverage first,
// then served quality Q, then the part's own frame. Also when two plans count as distinct.
#ifndef SETUP_PLANNER_CORE_PLAN_PLAN_RANKING_H_
#define SETUP_PLANNER_CORE_PLAN_PLAN_RANKING_H_

#include <cstddef>
#include <vector>

#include "core/common/vec3.h"

namespace sp::plan_internal {

struct PlanScore {
  double covered = 0.0;      // area (faces) or weight (samples) reached by some direction
  double quality = 0.0;      // Q on the same elements
  int frame_directions = 0;  // directions along a part axis or a large planar-face normal
};

// Indices of `scores`, best first. With C* the largest coverage: plans covering at least
// C* - kCoverageTolerance * total are eligible; among them, with Q* their largest Q, those with
// Q >= (1 - kQualityTolerance) Q* come first, by most frame directions, then Q, then coverage;
// then the other eligible plans by Q; then the rest by coverage, then Q. Ties keep input order.
std::vector<size_t> RankPlans(const std::vector<PlanScore>& scores, double total);

// False when the plans have the same number of directions and a one-to-one matching puts every
// direction of `a` within kDistinctPlanAngle of its partner in `b`.
bool DistinctPlans(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_PLAN_RANKING_H_
