#include "core/visibility/cluster_dual.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp {

ClusterDual ComputeClusterDual(const std::vector<VisibilityCone>& cones, const std::vector<int32_t>& members) {
  ClusterDual dual;
  for (int32_t m : members) {
    SP_CHECK(m >= 0 && static_cast<size_t>(m) < cones.size());
    if (cones[m].region.IsEmpty()) dual.conflicting.push_back(m);
  }
  for (int32_t m : members) {
    const SphericalPolygon& cone = cones[m].region;
    if (cone.IsEmpty() || cone.IsWholeSphere()) continue;
    SphericalPolygon next = dual.region.Intersect(cone);
    if (next.IsEmpty()) {
      dual.conflicting.push_back(m);
    } else {
      dual.region = std::move(next);
    }
  }
  return dual;
}

absl::StatusOr<std::vector<ClusterDual>> ComputeClusterDuals(const std::vector<VisibilityCone>& cones,
                                                             const std::vector<std::vector<int32_t>>& clusters,
                                                             const StopToken& stop) {
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (size_t k = 0; k < clusters[c].size(); ++k) {
      const int32_t m = clusters[c][k];
      if (m < 0 || static_cast<size_t>(m) >= cones.size()) {
        return absl::InvalidArgumentError(
            absl::StrCat("cluster ", c, " member ", k, " is sample ", m, ", outside 0..", cones.size() - 1));
      }
    }
  }
  std::vector<ClusterDual> duals(clusters.size());
  SP_RETURN_IF_ERROR(ParallelForChunks(clusters.size(), 1, stop, [&](size_t begin, size_t end) {
    for (size_t c = begin; c != end; ++c) {
      duals[c] = ComputeClusterDual(cones, clusters[c]);
    }
  }));
  return duals;
}

}  // namespace sp
