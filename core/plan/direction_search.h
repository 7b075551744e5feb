// Stage 5 of the plan: the search for the directions themselves, coverage first (docs/MHP.md,
// "What the planner optimises"). Candidates are the D sampled directions of the visibility
// maps, the part's frame directions (±X, ±Y, ±Z of the input and the normals of its largest
// planar regions) and the MHP stage's directions; each candidate knows exactly which reachable
// samples it serves (the maps for sampled directions, the oracle for the others). Every pair is
// scored on the samples: its covered weight from a weighted Gram matrix of the served bits, its
// Q by a branch and bound. The planner then confirms a short list exactly on the faces.
#ifndef SETUP_PLANNER_CORE_PLAN_DIRECTION_SEARCH_H_
#define SETUP_PLANNER_CORE_PLAN_DIRECTION_SEARCH_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/plan/face_assignment.h"
#include "core/plan/plan_context.h"
#include "core/plan/plan_ranking.h"

namespace sp::plan_internal {

// ±x, ±y, ±z of the part's frame (part_frame.h), then the mean normals of the largest planar
// regions (faces grouped by normal rounded to 1e-6; groups of at least 1% of the area, at most
// 12, largest first), each unit, none repeated. Errors: from `stop`.
absl::StatusOr<std::vector<Vec3>> FrameDirections(const FaceFrame& faces, const PartFrame& part_frame,
                                                  const StopToken& stop);

// Directions on the great circle perpendicular to each axis of the part's frame whose faces
// (normal +-axis to kAxisCircleFaceAngle) cover at least 1 % of the area, every 360 / kAxisCircleSteps degrees (the
// axes left out): a direction there is exactly perpendicular to that axis, so it reaches both walls of a slot or pocket
// across it at 90 degrees, which no evenly spread direction does. Parts without such walls (a torus, a sphere) get
// none.
inline constexpr int kAxisCircleSteps = 72;
// Wider than the 1e-7 rad by which a large face's normal moves when a turned part's coordinates
// are rounded to float, so a turned part keeps its circles.
inline constexpr double kAxisCircleFaceAngle = 1e-5;
std::vector<Vec3> AxisCircleDirections(const FaceFrame& faces, const PartFrame& part_frame);

struct CandidateDirections {
  std::vector<Vec3> directions;  // #C unit vectors, sampled ones first (index = map direction)
  std::vector<uint8_t> frame;    // #C: 1 for a frame direction
  size_t words = 0;              // ceil(#reachable / 64)
  std::vector<uint64_t> served;  // #C x words: bit i = reachable sample i is accessible
  std::vector<double> covered;   // #C: weight of the samples served
  std::vector<double> quality;   // #C: sum of w N . n over the samples served
  bool Served(size_t c, size_t i) const { return (served[c * words + (i >> 6)] >> (i & 63)) & 1u; }
};

// `frame`, `engine` and AxisCircleDirections() are added after the sampled ones (exact duplicates
// dropped);
// their served bits cost one oracle pass over the reachable samples. Errors: from `stop`.
absl::StatusOr<CandidateDirections> BuildCandidates(const PlanScene& ctx, PlanCache& cache,
                                                    const std::vector<Vec3>& frame, const std::vector<Vec3>& engine,
                                                    const StopToken& stop);

// G[a * C + b] for candidates a < b (0 elsewhere): the weight of the reachable samples both a and
// b serve, for any weights (EligiblePairs computes the entries of equal weights as popcounts
// instead). Summed in fixed chunks of samples, each in sample order, so the same at any thread
// count. On a stop, `status` is set from `stop` and the matrix is partial.
std::vector<double> WeightedGram(const PlanScene& ctx, const CandidateDirections& cands, const StopToken& stop,
                                 absl::Status* status);
// Sample-level score of candidate indices `picks` (coverage, Q, frame count).
PlanScore ScorePicks(const PlanScene& ctx, const CandidateDirections& cands, const std::vector<int>& picks);

// The pairs a < b of candidates, in that order, with their coverage covered[a] + covered[b] -
// G[a, b]; and the eligible ones (coverage within kCoverageTolerance x `total` of the best), by
// the bound Q(a) + Q(b) on their Q, highest first (ties in pair order): what the pair search
// scans. Errors: from `stop`.
struct CandidatePair {
  int a, b;
  double covered;
};
// Q(a) + Q(b): the bound on the pair's Q that orders the scan.
inline double QualityBound(const CandidateDirections& cands, const CandidatePair& pair) {
  return cands.quality[pair.a] + cands.quality[pair.b];
}
struct PairScan {
  std::vector<CandidatePair> pairs;
  std::vector<size_t> eligible;  // indices into pairs
};
absl::StatusOr<PairScan> EligiblePairs(const PlanScene& ctx, const CandidateDirections& cands, double total,
                                       const StopToken& stop);

// A plan of candidate indices and its sample-level score.
struct ScoredPlan {
  std::vector<int> picks;
  PlanScore score;
};
// What SearchPlans returns, from the plans it scored (`total`: the samples' whole weight): the
// best in RankPlans' order, up to `distinct` - 1 further plans distinct from those before
// (DistinctPlans), then the widest plan and the best frame-only plan when not already listed.
std::vector<std::vector<int>> PlansFromScored(const CandidateDirections& cands, const std::vector<ScoredPlan>& scored,
                                              double total, int distinct);
// Plans of `size` 1 or 2 candidates in the sample-level ranking order of RankPlans: the first is
// the best plan; then up to `distinct` - 1 further plans, each distinct from those before it
// (DistinctPlans); then (when not already listed) the plan of largest coverage and the best plan
// made of frame directions only. Exact on the samples: every pair's coverage is computed, and Q
// is found by a branch and bound on the bound Q(a, b) <= Q(a) + Q(b).
std::vector<std::vector<int>> SearchPlans(const PlanScene& ctx, const CandidateDirections& cands, int size,
                                          int distinct, const StopToken& stop);

// Bits of the reachable samples that `picks` serve.
std::vector<uint64_t> ServedMask(const CandidateDirections& cands, const std::vector<int>& picks);

// Byte rows of `picks` over the `w` reachable samples, for the local refinement (SampleService).
SampleService ServiceOf(const CandidateDirections& cands, const std::vector<int>& picks, size_t w);

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_DIRECTION_SEARCH_H_
