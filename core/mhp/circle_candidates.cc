#include "core/mhp/circle_candidates.h"

#include <algorithm>

#include "core/common/margins.h"

namespace sp::mhp_internal {

void OnCircle::Set(const MergedInstance& merged, int a, int b, const std::vector<int>& on_circle) {
  pole_a = a;
  pole_b = b;
  units = on_circle;
  weighted.clear();
  all.clear();
  general.clear();
  hemi.clear();
  for (size_t p = 0; p < units.size(); ++p) {
    weighted.push_back(merged.weighted[units[p]]);
    (merged.hemisphere_dual[units[p]] ? hemi : general).push_back(p);
    all.push_back(p);
  }
  order.Build(merged.dirs, units, a, b);
}

void CandidateEvaluator::Evaluate(const OnCircle& circle, const SideBase& base, const Vec3& t1_base,
                                  const Vec3& t2_base, const std::vector<size_t>& set,
                                  const std::vector<Separable>& candidates, bool sorted,
                                  const std::vector<int>& assigned, const SplitKey& at) {
  scored_.clear();
  Vec3 total;
  for (size_t p : set) total += circle.weighted[p];
  for (size_t c = 0; c < candidates.size(); ++c) {
    const Vec3 t1 = t1_base + candidates[c].s1;
    const Vec3 t2 = t2_base + (total - candidates[c].s1);
    scored_.push_back({Norm(t1) + Norm(t2), t1, t2, c});
  }
  if (sorted) {
    std::sort(scored_.begin(), scored_.end(), [](const Scored& x, const Scored& y) {
      return x.bound != y.bound ? x.bound > y.bound : x.index < y.index;
    });
  }
  stats_->assignments += static_cast<int64_t>(scored_.size());
  int base_empty = -1;  // not known yet
  for (size_t r = 0; r < scored_.size(); ++r) {
    SplitKey key = at;
    key.rank += static_cast<int64_t>(r);
    // The margin covers the rounding of the norms and of t . N (|N| = 1 up to an ulp).
    if (best_->Dominates(PaddedBound(scored_[r].bound), key)) {
      if (sorted) {
        stats_->pruned += static_cast<int64_t>(scored_.size() - r);  // the rest too
        break;
      }
      ++stats_->pruned;
      continue;
    }
    // Every assignment only adds constraints to the two side intersections: when one of them is
    // already empty (most circles of an infeasible instance), none is feasible.
    if (base_empty < 0) base_empty = base(0).IsEmpty() || base(1).IsEmpty() ? 1 : 0;
    if (base_empty != 0) break;
    ++stats_->evaluated;
    SeparableAssignments::FlagsOf(circle.order, set, candidates[scored_[r].index], &flags_);
    double e[2];
    Vec3 n[2];
    bool feasible = true;
    for (int side = 0; side < 2 && feasible; ++side) {
      SphericalPolygon c = base(side);
      for (size_t q = 0; q < set.size() && !c.IsEmpty(); ++q) {
        if ((flags_[q] != 0) != (side == 0)) continue;
        const int j = circle.units[set[q]];
        // A hemisphere dual is a clip by the unit's own direction.
        c = merged_.hemisphere_dual[j] ? c.Clip(merged_.dirs[j]) : c.Intersect(merged_.duals[j]);
      }
      feasible = SideOptimum(c, side == 0 ? scored_[r].t1 : scored_[r].t2, &e[side], &n[side]);
    }
    if (!feasible) continue;
    if (best_->IsBeatenBy(e[0] + e[1], key)) {
      best_->feasible = true;
      best_->key = key;
      best_->objective = e[0] + e[1];
      best_->split.a = circle.pole_a;
      best_->split.b = circle.pole_b;
      best_->split.on_circle = circle.units;
      best_->split.on_side1.assign(circle.units.size(), 0);
      for (size_t p = 0; p < circle.units.size(); ++p) best_->split.on_side1[p] = assigned[p] == 0;
      for (size_t q = 0; q < set.size(); ++q) best_->split.on_side1[set[q]] = flags_[q];
      best_->n1 = n[0];
      best_->n2 = n[1];
      best_->Publish();
    }
  }
}

}  // namespace sp::mhp_internal
