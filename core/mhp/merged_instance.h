// Internal to core/mhp: the instance after validation, normalisation and merging of exact
// duplicate directions (weights summed, duals intersected), and the pieces both solvers share:
// evaluating one side (Appendix B via SphericalPolygon::ClosestPoint) and turning the best
// split back into input indices.
#ifndef SETUP_PLANNER_CORE_MHP_MERGED_INSTANCE_H_
#define SETUP_PLANNER_CORE_MHP_MERGED_INSTANCE_H_

#include <cstdint>
#include <limits>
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

// Best split found so far.
struct Best {
  bool feasible = false;
  double objective = -std::numeric_limits<double>::infinity();
  Split split;
  Vec3 n1;
  Vec3 n2;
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
