// Stage 6 of the plan: more than two setups (Tang & Liu 2005, §6 recurses on what is left; here
// the recursion aims at the unmachined area first, then at quality), and `--setups auto`: the
// fewest setups that reach everything some direction reaches with this tool.
#ifndef SETUP_PLANNER_CORE_PLAN_MORE_SETUPS_H_
#define SETUP_PLANNER_CORE_PLAN_MORE_SETUPS_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/plan/direction_search.h"
#include "core/plan/plan_context.h"

namespace sp::plan_internal {

// Weight of the reachable samples some candidate serves.
double ServableWeight(const PlanScene& ctx, const CandidateDirections& cands);

// Adds candidates to `picks` one at a time, on the samples: the one serving the most weight no
// pick serves yet, among those within kCoverageTolerance * area / kMaxSetups of that gain the one
// raising Q most (then a frame direction, then the lower index). Stops at `target` directions;
// with `until_reached`, also once what is left of the servable weight is within
// kCoverageTolerance of the part's area (or nothing more can be served). Once `stop` fires it
// returns what it has (the caller checks the token).
std::vector<int> AddSetups(const PlanScene& ctx, const CandidateDirections& cands, std::vector<int> picks, int target,
                           bool until_reached, const StopToken& stop);

// `--setups auto` on the faces: `faces` are valid faces no pick reaches. Their exact rows over
// every candidate are traced; while the area some candidate reaches among them exceeds
// `tolerance_area` and picks has fewer than `max_count` entries, the candidate reaching the most
// of that area is added (ties: lower index). Returns the picks added; `*left_reachable_area` is
// the reachable area still unreached. Errors: from `stop`.
absl::StatusOr<std::vector<int>> CoverLeftoverFaces(const PlanScene& ctx, PlanCache& cache,
                                                    const CandidateDirections& cands, const std::vector<int32_t>& faces,
                                                    size_t picks_count, size_t max_count, double tolerance_area,
                                                    const StopToken& stop, double* left_reachable_area);

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_MORE_SETUPS_H_
