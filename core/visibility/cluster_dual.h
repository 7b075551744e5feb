// Duals of normal clusters: V*(n_i) = the intersection of the visibility cones of the samples
// whose normals form cluster i (Tang & Liu 2005, §3.2, Fig. 4, and §4.2). Pipeline
// stage Accessibility -> Duals, consumed by core/mhp through core/plan. An empty dual is a
// result, not an error: it names the samples that emptied it so the planner can split the
// cluster.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_CLUSTER_DUAL_H_
#define SETUP_PLANNER_CORE_VISIBILITY_CLUSTER_DUAL_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/spherical/spherical_polygon.h"
#include "core/visibility/visibility_cone.h"

namespace sp {

struct ClusterDual {
  // The intersection of the cones of every member not listed in `conflicting`; equal to the
  // full dual when `conflicting` is empty. Never empty unless every member conflicts.
  SphericalPolygon region;
  // Members (sample indices, in the given order) whose cone made the running intersection
  // empty — accessible-from-nowhere samples first — and that were left out of `region`.
  std::vector<int32_t> conflicting;
  bool empty() const { return !conflicting.empty(); }  // the full dual is empty
};

// Dual of one cluster. `members` are indices into `cones` (#S). Members are intersected in the
// given order; a member whose cone would empty the running intersection is recorded as
// conflicting and skipped, so the planner can move exactly those samples to another cluster.
// Precondition: every member index is in range (SP_CHECK). Thread-safe.
ClusterDual ComputeClusterDual(const std::vector<VisibilityCone>& cones, const std::vector<int32_t>& members);

// Duals of many clusters in parallel (oneTBB), element i for clusters[i].
// Errors: InvalidArgument naming the cluster and member index out of range; Cancelled /
// DeadlineExceeded from `stop`.
absl::StatusOr<std::vector<ClusterDual>> ComputeClusterDuals(const std::vector<VisibilityCone>& cones,
                                                             const std::vector<std::vector<int32_t>>& clusters,
                                                             const StopToken& stop = {});

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_VISIBILITY_CLUSTER_DUAL_H_
