// Stage 4 of the plan: Tang & Liu 2005, §3-4 on the reachable samples. Weighted Gauss image
// (clusters of sample normals), the visibility dual of each cluster (clusters whose dual is empty
// are split), and the exact dual-constrained MHP sweep. Its two directions are the planner's
// quality engine: they join the candidate directions of the direction search
// (direction_search.h), which puts coverage first (docs/MHP.md).
#ifndef SETUP_PLANNER_CORE_PLAN_MHP_STAGE_H_
#define SETUP_PLANNER_CORE_PLAN_MHP_STAGE_H_

#include <array>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/plan/plan_context.h"
#include "core/plan/setup_plan.h"
#include "core/spherical/spherical_polygon.h"

namespace sp::plan_internal {

struct MhpStageResult {
  std::array<Vec3, 2> directions;
  bool feasible = false;  // the full dual-constrained instance had a feasible split
  std::string note;       // what was relaxed, when it was not
  // When relaxed: the all-hemisphere split's directions too (another candidate for the search).
  std::vector<Vec3> more_directions;
  double objective = 0.0;
  // The MHP instance's clusters (distinct normals, weights, visibility duals) with their side.
  std::vector<GaussCluster> clusters;
  std::vector<SphericalPolygon> duals;
  int64_t splits = 0;
  int64_t set_aside = 0;  // samples left out of the MHP instance (MergeDuplicateNormals)
};

// `subset`: indices of reachable samples. Errors: the MHP solvers', Cancelled/DeadlineExceeded.
absl::StatusOr<MhpStageResult> SolveTwoSetups(const PlanScene& ctx, const std::vector<int32_t>& subset,
                                              const PlanOptions& options, const StopToken& stop);

// The paper's E for any directions, with visibility as the hard constraint it is in §3.3: each
// cluster counts with the direction of largest N . n among those inside its dual (exact
// SphericalPolygon::Contains), and adds nothing when no direction is; sets each cluster's setup
// (-1 for none). Returns E.
double ClusterObjective(const std::vector<SphericalPolygon>& duals, const std::vector<Vec3>& directions,
                        std::vector<GaussCluster>* clusters);

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_MHP_STAGE_H_
