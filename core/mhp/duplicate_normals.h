// Merging weighted normals that share one exact direction before an MHP instance is built. The
// MHP solvers merge exact duplicates themselves (weights summed, duals intersected, docs/MHP.md);
// this is the caller-side step for the planner: a cluster split off its parent because its dual
// conflicted (core/plan/mhp_stage.cc) has exactly its parent's normal, and merging it back would
// re-empty the merged dual. So same-direction normals are merged heaviest first, and one whose dual
// would empty the merged dual is set aside (left out of the instance) rather than merged.
#ifndef SETUP_PLANNER_CORE_MHP_DUPLICATE_NORMALS_H_
#define SETUP_PLANNER_CORE_MHP_DUPLICATE_NORMALS_H_

#include <cstdint>
#include <vector>

#include "core/common/vec3.h"
#include "core/mhp/mhp.h"
#include "core/spherical/spherical_polygon.h"

namespace sp {

struct MergedNormals {
  MhpInstance instance;        // distinct directions (exact test of SameDirection on unit vectors)
  std::vector<int32_t> entry;  // #input: index into instance.normals, or -1 when set aside
};

// normals, weights and duals have one entry per input item (same length; normals non-zero).
// Items are visited in decreasing weight (ties: input order) and merged into the first instance
// normal with exactly the same direction (the test and normalisation the solvers apply); an item
// whose dual would make the merged dual empty is set aside (entry -1). O(n u) exact tests for u
// distinct directions.
MergedNormals MergeDuplicateNormals(const std::vector<Vec3>& normals, const std::vector<double>& weights,
                                    const std::vector<SphericalPolygon>& duals);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MHP_DUPLICATE_NORMALS_H_
