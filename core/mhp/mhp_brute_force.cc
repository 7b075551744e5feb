// Reference solver: deliberately simple, shares nothing with the sweep except the merge step
// and SphericalPolygon. Every valid split is a split of a circle whose pole is an extreme ray of
// the split's (closed, polyhedral) cone of admissible poles, i.e. a pole dirs[a] x dirs[b]; so
// enumerating those circles with every on-circle assignment covers every split (docs/MHP.md).
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/mhp/merged_instance.h"
#include "core/mhp/mhp.h"
#include "core/spherical/exact_predicates.h"

namespace sp {

using mhp_internal::Best;
using mhp_internal::MergedInstance;

namespace {

constexpr int kMaxBruteOnCircle = 20;

// Every assignment of on[i..] on top of sides (c1, t1) and (c2, t2): a plain depth-first
// enumeration of all 2^k leaves, no pruning (only the intersections along the path are shared,
// so a leaf costs O(1) intersections instead of O(k)).
void Enumerate(const MergedInstance& merged, int a, int b, const std::vector<int>& on, size_t i,
               const SphericalPolygon& c1, const SphericalPolygon& c2, const Vec3& t1, const Vec3& t2,
               std::vector<uint8_t>* on_side1, Best* best, MhpStats* stats) {
  if (i == on.size()) {
    ++stats->assignments;
    ++stats->evaluated;
    double e1, e2;
    Vec3 n1, n2;
    if (!mhp_internal::SideOptimum(c1, t1, &e1, &n1)) return;
    if (!mhp_internal::SideOptimum(c2, t2, &e2, &n2)) return;
    if (!best->feasible || e1 + e2 > best->objective) {
      best->feasible = true;
      best->objective = e1 + e2;
      best->split = {a, b, on, *on_side1};
      best->n1 = n1;
      best->n2 = n2;
    }
    return;
  }
  const int j = on[i];
  (*on_side1)[i] = 1;
  Enumerate(merged, a, b, on, i + 1, c1.Intersect(merged.duals[j]), c2, t1 + merged.weighted[j], t2, on_side1, best,
            stats);
  (*on_side1)[i] = 0;
  Enumerate(merged, a, b, on, i + 1, c1, c2.Intersect(merged.duals[j]), t1, t2 + merged.weighted[j], on_side1, best,
            stats);
}

// Tries every assignment of `on` for the circle (a, b) with fixed sides `up` and `down`.
absl::Status TryCircle(const MergedInstance& merged, int a, int b, const std::vector<int>& up,
                       const std::vector<int>& down, const std::vector<int>& on, Best* best, MhpStats* stats) {
  if (static_cast<int>(on.size()) > kMaxBruteOnCircle) {
    return absl::ResourceExhaustedError(absl::StrCat("brute force: a great circle carries ", on.size(),
                                                     " distinct normals (more than ", kMaxBruteOnCircle,
                                                     "); use the sweep"));
  }
  ++stats->circles;
  if (on.size() >= 3) ++stats->degenerate_circles;
  // The off-circle part of each side, intersected from scratch for this circle.
  SphericalPolygon up_dual, down_dual;
  Vec3 up_sum, down_sum;
  for (int j : up) {
    up_dual = up_dual.Intersect(merged.duals[j]);
    up_sum += merged.weighted[j];
  }
  for (int j : down) {
    down_dual = down_dual.Intersect(merged.duals[j]);
    down_sum += merged.weighted[j];
  }
  std::vector<uint8_t> on_side1(on.size(), 0);
  Enumerate(merged, a, b, on, 0, up_dual, down_dual, up_sum, down_sum, &on_side1, best, stats);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<MhpSolution> SolveMhpBruteForce(const MhpInstance& instance, const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(const MergedInstance merged, mhp_internal::MergeInstance(instance));
  MhpStats stats;
  stats.input_normals = static_cast<int64_t>(instance.normals.size());
  const int u = static_cast<int>(merged.dirs.size());
  stats.unique_normals = u;
  Best best;
  if (u == 0) {
    best.feasible = true;
    best.objective = 0.0;
    return mhp_internal::MakeSolution(instance, merged, best, stats);
  }
  bool any_pair = false;
  for (int a = 0; a < u; ++a) {
    SP_RETURN_IF_ERROR(stop.Check());
    for (int b = a + 1; b < u; ++b) {
      if (AreParallel(merged.dirs[a], merged.dirs[b])) continue;
      any_pair = true;
      std::vector<int> up, down, on;
      int first_independent = -1;  // smallest on-circle index not parallel to dirs[a]
      for (int j = 0; j < u; ++j) {
        const int s = mhp_internal::SideOf(merged, a, b, j);
        if (s > 0) {
          up.push_back(j);
        } else if (s < 0) {
          down.push_back(j);
        } else {
          on.push_back(j);
          if (first_independent < 0 && !AreParallel(merged.dirs[a], merged.dirs[j])) {
            first_independent = j;
          }
        }
      }
      // Each circle once: from its smallest normal and the smallest one independent of it.
      if (on.front() != a || first_independent != b) continue;
      SP_RETURN_IF_ERROR(TryCircle(merged, a, b, up, down, on, &best, &stats));
    }
  }
  if (!any_pair) {
    // All directions parallel (one direction or an antipodal pair): any circle through them.
    std::vector<int> on;
    for (int j = 0; j < u; ++j) on.push_back(j);
    SP_RETURN_IF_ERROR(TryCircle(merged, 0, -1, {}, {}, on, &best, &stats));
  }
  return mhp_internal::MakeSolution(instance, merged, best, stats);
}

}  // namespace sp
