// Internal to core/mhp: the exact assignment of a circle's general-dual units (docs/MHP.md,
// "On-circle search"). A depth-first branch and bound assigns the units whose duals are general
// polygons exactly, with the separable assignments of the hemisphere-dual ones at each leaf. A
// node is only ever cut by an empty side intersection or by an upper bound on every completion
// that does not beat the best E found so far.
#ifndef SETUP_PLANNER_CORE_MHP_ON_CIRCLE_SEARCH_H_
#define SETUP_PLANNER_CORE_MHP_ON_CIRCLE_SEARCH_H_

#include <array>
#include <cstddef>
#include <vector>

#include "absl/status/status.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mhp/circle_candidates.h"
#include "core/mhp/merged_instance.h"
#include "core/mhp/mhp.h"
#include "core/mhp/separable_assignments.h"
#include "core/spherical/spherical_polygon.h"

namespace sp::mhp_internal {

class OnCircleSearch {
 public:
  // `evaluator` evaluates the leaves; all three must outlive the search.
  OnCircleSearch(const MergedInstance& merged, const MhpOptions& options, CandidateEvaluator* evaluator, Best* best,
                 MhpStats* stats)
      : merged_(merged), options_(options), evaluator_(evaluator), best_(best), stats_(stats) {}

  // Searches the assignments of circle.general on top of the off-circle side intersections
  // `root` (both non-empty) and sums up_sum, down_sum; `hemi_candidates` are the separable
  // assignments of circle.hemi. Stops at options.max_branch_nodes (counted in stats, over all
  // circles): *truncated then says the circle was not searched to the end. Errors: Cancelled /
  // DeadlineExceeded from `stop` (polled every 1024 nodes). `at`: the key of the search's first
  // leaf candidate (stage 1); later leaves follow it in the serial order, and a node is cut only
  // when the best dominates every leaf below it (Best::Dominates).
  absl::Status Run(const OnCircle& circle, std::array<SphericalPolygon, 2> root, const Vec3& up_sum,
                   const Vec3& down_sum, const std::vector<Separable>& hemi_candidates, const StopToken& stop,
                   const SplitKey& at, bool* truncated);

 private:
  // One node: the general units outside `free` are assigned (their sides in assigned_), `c` and
  // `t` are the side intersections and sums with them applied.
  struct Node {
    std::array<SphericalPolygon, 2> c;
    std::array<Vec3, 2> t;
    std::vector<size_t> free;  // positions of the unassigned general units
    // Per free unit (aligned with `free`): c[s] ∩ its dual; per hemisphere-dual unit (aligned
    // with circle.hemi): whether it fits side s. Valid for side s when fresh[s]: a child changes
    // one side only, so it inherits the other side's intersections (half the polygon work).
    std::vector<std::array<SphericalPolygon, 2>> inter;
    std::vector<std::array<bool, 2>> hemi_fits;
    std::array<bool, 2> fresh = {false, false};
  };

  absl::Status Search(Node node);
  void Assign(Node* node, size_t q, int side, SphericalPolygon side_dual);
  bool Propagate(Node* node);
  void SetRemaining(const Node& node);
  double ZonotopeBound(const Node& node);
  bool SupportZonotopeBoundBeatsBest(const Node& node, double slack);
  const Vec3& W(size_t position) const { return circle_->weighted[position]; }

  const MergedInstance& merged_;
  const MhpOptions& options_;
  CandidateEvaluator* evaluator_;
  Best* best_;
  MhpStats* stats_;
  SeparableAssignments separable_;
  // Per-run state (buffers reused across runs).
  const OnCircle* circle_ = nullptr;
  const std::vector<Separable>* hemi_candidates_ = nullptr;
  const StopToken* stop_ = nullptr;
  std::vector<size_t> remaining_;
  std::vector<Separable> bound_candidates_;
  std::vector<CandidateEvaluator::Scored> bound_order_;
  std::vector<int> assigned_;  // per position: 0 side 1, 1 side 2, -1 not (yet) assigned
  std::vector<int> prefer_;    // per free unit: side tried first
  std::vector<double> gap_;    // per free unit: |a_u - b_u|
  bool budget_hit_ = false;    // max_branch_nodes reached during this run
  SplitKey next_key_;          // of the next leaf candidate
};

// h_C(x) = max over N in C of N . x, for a non-empty C (Appendix B's optimum).
double Support(const SphericalPolygon& c, const Vec3& x);

}  // namespace sp::mhp_internal

#endif  // SETUP_PLANNER_CORE_MHP_ON_CIRCLE_SEARCH_H_
