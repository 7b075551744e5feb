// Internal to core/mhp: the instance after validation, normalisation and merging of exact
// duplicate directions (weights summed, duals intersected), and the pieces both solvers share:
// evaluating one side (Appendix B via SphericalPolygon::ClosestPoint) and turning the best
// split back into input indices.
#ifndef SETUP_PLANNER_CORE_MHP_MERGED_INSTANCE_H_
#define SETUP_PLANNER_CORE_MHP_MERGED_INSTANCE_H_

#include <atomic>
#include <cstdint>
#include <limits>
#include <tuple>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/vec3.h"
#include "core/mhp/mhp.h"
#include "core/spherical/spherical_polygon.h"

namespace sp::mhp_internal {

struct MergedInstance {
  std::vector<Vec3> dirs;                 // #u unit directions, pairwise not the same direction
  std::vector<Vec3> weighted;             // #u: (sum of merged weights) * dirs[j]
  std::vector<SphericalPolygon> duals;    // #u: intersection of the merged duals
  std::vector<std::vector<int>> members;  // #u: input indices merged into j (ascending)
  std::vector<int> antipode;              // #u: index of the exactly opposite direction or -1
  std::vector<double> weight;             // #u: sum of merged weights (= |weighted[j]|)
  // #u: duals[j] is exactly the hemisphere of dirs[j] (the convex-part dual). Such normals on a
  // circle only need the separable on-circle assignments (docs/MHP.md, "On-circle normals").
  std::vector<bool> hemisphere_dual;
  bool any_empty_dual = false;
};

// Validates, normalises and merges. O(m^2) exact parallel tests.
absl::StatusOr<MergedInstance> MergeInstance(const MhpInstance& instance);

// A split of the unique directions: the circle with pole q = dirs[a] x dirs[b] (b = -1: a pole
// orthogonal to every direction, used when all are parallel) puts j with q . dirs[j] > 0 on
// side 1, < 0 on side 2, and on_circle[i] on side 1 iff on_side1[i] is non-zero.
struct Split {
  int a = -1;
  int b = -1;
  std::vector<int> on_circle;
  std::vector<uint8_t> on_side1;  // same length as on_circle
};

// Where a split stands in the serial sweep's order: the pivot, the circle about it (its ray
// index), the stage (0: separable assignments, 1: the on-circle search) and the rank within the
// stage. The sweep returns the largest E and, among splits with the same E (equal doubles), the
// one with the smallest key: the serial order's first best, whatever order the pivots ran in.
struct SplitKey {
  int64_t pivot = 0;
  int64_t circle = 0;
  int64_t stage = 0;
  int64_t rank = 0;
  bool operator<(const SplitKey& o) const {
    return std::tie(pivot, circle, stage, rank) < std::tie(o.pivot, o.circle, o.stage, o.rank);
  }
};

// Best split found so far.
struct Best {
  bool feasible = false;
  double objective = -std::numeric_limits<double>::infinity();
  Split split;
  Vec3 n1;
  Vec3 n2;
  SplitKey key;
  // The largest E that any pivot has found so far (the parallel sweep's other workers included),
  // or null. Its split may come later in the serial order, so it only cuts bounds strictly below.
  std::atomic<double>* shared = nullptr;

  // Whether a split of E `e` at `at` replaces this one.
  bool IsBeatenBy(double e, const SplitKey& at) const {
    return !feasible || e > objective || (e == objective && at < key);
  }
  // Whether no split whose E is at most `bound` and whose key is at least `from` can replace
  // this one or win over the shared value. `bound` must already include its rounding margin.
  bool Dominates(double bound, const SplitKey& from) const {
    if (shared != nullptr && bound < shared->load(std::memory_order_relaxed)) return true;
    return feasible && (bound < objective || (bound == objective && key < from));
  }
  // Raises `shared` to `objective` (after this best improved).
  void Publish();
};

// max over N in c of t . N, and that N; false when c is empty.
bool SideOptimum(const SphericalPolygon& c, const Vec3& t, double* value, Vec3* direction);

// Sign of pole(split) . dirs[j]: OrientationSign(dirs[a], dirs[b], dirs[j]), or 0 when b = -1.
int SideOf(const MergedInstance& merged, int a, int b, int j);

// Builds the solution (members mapped back to input indices, objective recomputed).
MhpSolution MakeSolution(const MhpInstance& instance, const MergedInstance& merged, const Best& best,
                         const MhpStats& stats);

}  // namespace sp::mhp_internal

#endif  // SETUP_PLANNER_CORE_MHP_MERGED_INSTANCE_H_
