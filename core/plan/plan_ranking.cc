#include "core/plan/plan_ranking.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <tuple>

#include "core/plan/plan_options.h"

namespace sp::plan_internal {

std::vector<size_t> RankPlans(const std::vector<PlanScore>& scores, double total) {
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), size_t{0});
  if (scores.empty()) return order;
  double best_covered = scores[0].covered;
  for (const PlanScore& s : scores) best_covered = std::max(best_covered, s.covered);
  const double covered_floor = best_covered - kCoverageTolerance * total;
  double best_quality = 0.0;
  for (const PlanScore& s : scores) {
    if (s.covered >= covered_floor) best_quality = std::max(best_quality, s.quality);
  }
  const double quality_floor = (1.0 - kQualityTolerance) * best_quality;
  auto tier = [&](const PlanScore& s) {
    if (s.covered < covered_floor) return 2;
    return s.quality >= quality_floor ? 0 : 1;
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    const PlanScore& a = scores[x];
    const PlanScore& b = scores[y];
    const int ta = tier(a), tb = tier(b);
    if (ta != tb) return ta < tb;
    if (ta == 0) {
      return std::make_tuple(a.frame_directions, a.quality, a.covered) >
             std::make_tuple(b.frame_directions, b.quality, b.covered);
    }
    if (ta == 1) return std::make_tuple(a.quality, a.covered) > std::make_tuple(b.quality, b.covered);
    return std::make_tuple(a.covered, a.quality) > std::make_tuple(b.covered, b.quality);
  });
  return order;
}

bool DistinctPlans(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return true;
  const size_t n = a.size();
  const double cos_limit = std::cos(kDistinctPlanAngle);
  auto close = [&](size_t i, size_t j) { return Dot(Normalized(a[i]), Normalized(b[j])) >= cos_limit; };
  // Kuhn's augmenting paths on the n x n "within the angle" graph (n <= kMaxSetups).
  std::vector<int> partner_of_b(n, -1);
  std::function<bool(size_t, std::vector<bool>&)> augment = [&](size_t i, std::vector<bool>& seen) {
    for (size_t j = 0; j < n; ++j) {
      if (seen[j] || !close(i, j)) continue;
      seen[j] = true;
      if (partner_of_b[j] < 0 || augment(static_cast<size_t>(partner_of_b[j]), seen)) {
        partner_of_b[j] = static_cast<int>(i);
        return true;
      }
    }
    return false;
  };
  for (size_t i = 0; i < n; ++i) {
    std::vector<bool> seen(n, false);
    if (!augment(i, seen)) return true;
  }
  return false;
}

}  // namespace sp::plan_internal
