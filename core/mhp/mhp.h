// Maximum hemispherical partitioning (MHP), Tang & Liu 2005, §3.3 (problem), §4.3 (the sweep
// MHP_Point about each pivot normal) and Appendix B (the optimal direction of one side). Used by
// core/plan (two setup directions from the clustered Gauss image and its visibility duals), the
// SolveMhp RPC and `setup-planner mhp`.
//
// Problem: unit normals n_1..n_m with weights w_i >= 0 and duals V*_i (convex spherical
// polygons). Choose a great circle splitting the normals into S1 and S2 (normals on the circle
// may go to either side, in any combination; a side may be empty) and unit N1 in the
// intersection of V*_i over S1, N2 in that over S2, maximising
//   E = sum_{i in S1} w_i N1 . n_i + sum_{i in S2} w_i N2 . n_i.
// Both solvers return the exact optimum over every split the definition allows: which normals
// lie on a circle, and whether a side's dual intersection is empty, are decided with exact
// predicates on the (normalised) input. See docs/MHP.md for the argument. The one way the sweep
// can return less than a proven optimum is the safety valve MhpOptions::max_branch_nodes (an
// on-circle search exponential in the number of general-dual normals on one circle); then
// MhpSolution::proven_optimal is false.
#ifndef SETUP_PLANNER_CORE_MHP_MHP_H_
#define SETUP_PLANNER_CORE_MHP_MHP_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/spherical/spherical_polygon.h"

namespace sp {

struct MhpInstance {
  std::vector<Vec3> normals;    // #m directions, finite and non-zero (normalised internally)
  std::vector<double> weights;  // #m finite weights >= 0, or empty = all 1
  // #m duals, or empty = every dual is Hemisphere(normals[i]) (no visibility data, the
  // convex-part case). A polygon with no half-space is the whole sphere.
  std::vector<SphericalPolygon> duals;
};

struct MhpStats {
  int64_t input_normals = 0;
  int64_t unique_normals = 0;      // after merging exact duplicate directions
  int64_t circles = 0;             // distinct candidate great circles examined
  int64_t degenerate_circles = 0;  // circles carrying 3 or more distinct normals
  // Circles whose on-circle branch and bound was cut short by MhpOptions::max_branch_nodes
  // (every separable assignment of such a circle was still evaluated). 0 = proven optimal.
  int64_t truncated_circles = 0;
  int64_t separable_circles = 0;  // circles whose >= 4 hemisphere-dual normals took the
                                  // separable assignments only (docs/MHP.md)
  int64_t branch_nodes = 0;       // nodes of the on-circle branch and bound
  int64_t forced = 0;             // on-circle units forced to a side by an empty intersection
  int64_t assignments = 0;        // (circle, on-circle assignment) splits considered
  int64_t evaluated = 0;          // splits whose side optima were computed
  int64_t pruned = 0;             // splits or search nodes cut by an upper bound
};

struct MhpSide {
  Vec3 direction;            // unit N of this side (for an empty side: minus the other's)
  std::vector<int> members;  // ascending indices into MhpInstance::normals
};

struct MhpSolution {
  bool feasible = false;
  std::string reason;      // why no split is feasible (when !feasible)
  double objective = 0.0;  // E, recomputed from the input normals and weights
  // False only when the sweep's node budget (MhpOptions::max_branch_nodes) cut a circle's
  // search short: the answer is then a valid split (feasible, objective recomputed) but maybe
  // not the optimum, and when !feasible, infeasibility is not proven. Always true for the
  // brute force (which refuses what it cannot enumerate).
  bool proven_optimal = true;
  std::array<MhpSide, 2> sides;  // every input index appears in exactly one side
  MhpStats stats;
};

struct MhpOptions {
  // On a circle, the normals whose duals are general polygons (not their own hemisphere) are
  // assigned exactly by a branch and bound (docs/MHP.md, "On-circle search"); hemisphere-dual
  // normals need only their separable assignments. The search is exponential in the number of
  // general-dual normals on one circle at worst, so this caps its nodes per solve (all circles
  // together): once reached, the remaining searches stop, their circles count in
  // stats.truncated_circles and MhpSolution::proven_optimal is false. Must be >= 0 (else
  // InvalidArgument). A node costs O(k) polygon intersections for k general-dual normals on
  // the circle, so the default bounds a pathological solve to minutes (docs/PERFORMANCE.md,
  // "MHP sweep"; the StopToken applies as well).
  int64_t max_branch_nodes = 200'000;
  // Sweeps the pivots in parallel (oneTBB, core/common/parallel_for.h). The answer is the same
  // either way, bit for bit (E, directions, split, proven_optimal: docs/MHP.md, "The parallel
  // sweep"); only MhpStats::evaluated and MhpStats::pruned may differ, and they may differ
  // between parallel runs.
  bool parallel = true;
};

// InvalidArgument naming the field and index ("normals[3]: zero vector", "weights[2]: negative",
// "duals[1]: length ...") for wrong lengths, non-finite values, zero normals, negative weights.
absl::Status ValidateMhpInstance(const MhpInstance& instance);

// The sweep of Tang & Liu 2005, §4.3: for each pivot, one angular sort (O(m log m), exact
// comparisons) and a sliding window over the sorted normals whose side sums and dual
// intersections are kept in two-stack aggregates, so each circle costs O(1) aggregate updates
// (O(e) polygon work for duals with e edges). O(m^2 log m) for hemisphere duals.
// On-circle assignments: separable ones first, then (for general duals) the exact branch and
// bound of docs/MHP.md, exponential in the general-dual normals of one circle at worst. Runs of
// pivots go in parallel (MhpOptions::parallel) with the same answer as the serial order.
// Errors: ValidateMhpInstance's, InvalidArgument for a negative options.max_branch_nodes,
// Cancelled / DeadlineExceeded from `stop`.
absl::StatusOr<MhpSolution> SolveMhpSweep(const MhpInstance& instance, const StopToken& stop = {},
                                          const MhpOptions& options = {});

// Reference: every candidate circle through two normals (or any circle when all normals are
// parallel), every assignment of its on-circle normals, each side's dual intersected from
// scratch and its optimum taken from interior, edge and vertex candidates. O(m^3 e) or worse;
// for tests and `--algorithm brute`. ResourceExhausted when a circle carries more than 20
// distinct normals (2^20 assignments).
absl::StatusOr<MhpSolution> SolveMhpBruteForce(const MhpInstance& instance, const StopToken& stop = {});

// E of a given assignment: sum over sides of w_i direction . n_i (normals normalised).
// Precondition: a valid instance; `sides` cover indices in range.
double MhpObjective(const MhpInstance& instance, const std::array<MhpSide, 2>& sides);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MHP_MHP_H_
