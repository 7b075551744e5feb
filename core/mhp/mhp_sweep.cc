// The sweep of seed section 4.3 (MHP_Point about each pivot), made incremental.
//
// About a pivot a, the circles through a are the lines through the origin in the plane
// orthogonal to a. The other normals (except the antipode of a, which lies on every such
// circle) are sorted once by their angle about a with exact comparisons and grouped into rays
// of equal angle. The circle through ray s puts the rays strictly between s and its opposite on
// side 1 and the rest (past the opposite ray) on side 2: both are contiguous windows of the
// doubled ray sequence that only move forward as s advances. Each window keeps its weighted
// sum and its dual intersection in a two-stack (amortised O(1) pushes and pops) aggregate, so
// a circle costs O(1) aggregate operations plus the evaluation of its on-circle assignments,
// which is skipped when the bound |t1| + |t2| cannot beat the best E found so far.
#include <algorithm>
#include <cmath>

#include "core/common/status_macros.h"
#include "core/mhp/merged_instance.h"
#include "core/mhp/mhp.h"
#include "core/spherical/exact_predicates.h"

namespace sp {

using mhp_internal::Best;
using mhp_internal::MergedInstance;

namespace {

struct Ray {
  std::vector<int> members;  // unique-direction indices with this angle about the pivot
  Vec3 sum;
  SphericalPolygon dual;
  int min_index = 0;
};

// Sliding-window aggregate (two stacks): the front stack stores suffix aggregates, the back
// stack one running aggregate, so each element is combined O(1) times while in the window.
// Sums are kept eagerly (one vector add). Dual intersections are extended lazily, only when a
// circle needs them (most circles are pruned by the bound and never do): each element still
// enters each aggregate at most once per stack lifetime, so the amortised bound is unchanged.
class WindowAggregate {
 public:
  explicit WindowAggregate(const std::vector<Ray>* rays) : rays_(rays) {}

  bool empty() const { return front_.empty() && back_.empty(); }
  void Push(int index) {
    back_.push_back(index);
    back_sum_ += ray(index).sum;
  }
  int Front() {
    if (front_.empty()) Transfer();
    return front_.back().index;
  }
  void Pop() {
    if (front_.empty()) Transfer();
    front_.pop_back();
    front_ready_ = std::min(front_ready_, front_.size());
  }
  Vec3 Sum() const { return (front_.empty() ? Vec3{} : front_.back().sum) + back_sum_; }
  SphericalPolygon Dual() {
    for (; front_ready_ < front_.size(); ++front_ready_) {
      Entry& e = front_[front_ready_];
      e.dual = front_ready_ == 0 ? ray(e.index).dual
                                 : ray(e.index).dual.Intersect(front_[front_ready_ - 1].dual);
    }
    for (; back_ready_ < back_.size(); ++back_ready_) {
      back_dual_ = back_dual_.Intersect(ray(back_[back_ready_]).dual);
    }
    return front_.empty() ? back_dual_ : front_.back().dual.Intersect(back_dual_);
  }

 private:
  struct Entry {
    int index;
    Vec3 sum;               // of this element and every element below it in the front stack
    SphericalPolygon dual;  // likewise, valid for the lowest front_ready_ entries
  };
  const Ray& ray(int index) const { return (*rays_)[index % rays_->size()]; }
  void Transfer() {
    for (auto it = back_.rbegin(); it != back_.rend(); ++it) {
      const Vec3 below = front_.empty() ? Vec3{} : front_.back().sum;
      front_.push_back({*it, ray(*it).sum + below, SphericalPolygon()});
    }
    front_ready_ = 0;
    back_.clear();
    back_ready_ = 0;
    back_sum_ = Vec3{};
    back_dual_ = SphericalPolygon();
  }

  const std::vector<Ray>* rays_;
  std::vector<Entry> front_;
  size_t front_ready_ = 0;
  std::vector<int> back_;
  size_t back_ready_ = 0;
  Vec3 back_sum_;
  SphericalPolygon back_dual_;
};

// Evaluates every admissible assignment of the on-circle blocks for one circle.
class CircleEvaluator {
 public:
  CircleEvaluator(const MergedInstance& merged, const MhpOptions& options, Best* best,
                  MhpStats* stats)
      : merged_(merged), options_(options), best_(best), stats_(stats) {}

  // `blocks`: groups of unique indices on the circle; `pole_a`, `pole_b` define side 1.
  void Evaluate(int pole_a, int pole_b, const std::vector<std::vector<int>>& blocks,
                const Vec3& up_sum, const Vec3& down_sum, WindowAggregate* up,
                WindowAggregate* down) {
    std::vector<int> units;  // unique indices, one per free unit (exhaustive mode)
    size_t on_count = 0;
    for (const auto& b : blocks) on_count += b.size();
    ++stats_->circles;
    if (on_count >= 3) ++stats_->degenerate_circles;
    const bool exhaustive = static_cast<int>(on_count) <= options_.max_exhaustive_on_circle;
    if (!exhaustive) ++stats_->truncated_circles;
    std::vector<std::vector<int>> unit_members;
    if (exhaustive) {
      for (const auto& b : blocks) {
        for (int j : b) unit_members.push_back({j});
      }
    } else {
      for (const auto& b : blocks) {
        if (!b.empty()) unit_members.push_back(b);
      }
    }
    std::vector<Vec3> unit_sum(unit_members.size());
    for (size_t i = 0; i < unit_members.size(); ++i) {
      for (int j : unit_members[i]) unit_sum[i] += merged_.weighted[j];
    }
    bool have_duals = false;
    SphericalPolygon up_dual, down_dual;
    const uint64_t count = uint64_t{1} << unit_members.size();
    for (uint64_t mask = 0; mask < count; ++mask) {
      ++stats_->assignments;
      Vec3 t1 = up_sum, t2 = down_sum;
      for (size_t i = 0; i < unit_members.size(); ++i) {
        if ((mask >> i) & 1) {
          t1 += unit_sum[i];
        } else {
          t2 += unit_sum[i];
        }
      }
      // E of a side is at most |t| (N is a unit vector): a valid bound for pruning.
      if (best_->feasible && Norm(t1) + Norm(t2) <= best_->objective) {
        ++stats_->pruned;
        continue;
      }
      ++stats_->evaluated;
      if (!have_duals) {
        up_dual = up->Dual();
        down_dual = down->Dual();
        have_duals = true;
      }
      SphericalPolygon c1 = up_dual;
      for (size_t i = 0; i < unit_members.size() && !c1.IsEmpty(); ++i) {
        if ((mask >> i) & 1) {
          for (int j : unit_members[i]) c1 = c1.Intersect(merged_.duals[j]);
        }
      }
      double e1, e2;
      Vec3 n1, n2;
      if (!mhp_internal::SideOptimum(c1, t1, &e1, &n1)) continue;
      SphericalPolygon c2 = down_dual;
      for (size_t i = 0; i < unit_members.size() && !c2.IsEmpty(); ++i) {
        if (!((mask >> i) & 1)) {
          for (int j : unit_members[i]) c2 = c2.Intersect(merged_.duals[j]);
        }
      }
      if (!mhp_internal::SideOptimum(c2, t2, &e2, &n2)) continue;
      if (!best_->feasible || e1 + e2 > best_->objective) {
        best_->feasible = true;
        best_->objective = e1 + e2;
        best_->split.a = pole_a;
        best_->split.b = pole_b;
        best_->split.on_circle.clear();
        uint64_t full_mask = 0;
        for (size_t i = 0; i < unit_members.size(); ++i) {
          for (int j : unit_members[i]) {
            if ((mask >> i) & 1) full_mask |= uint64_t{1} << best_->split.on_circle.size();
            best_->split.on_circle.push_back(j);
          }
        }
        best_->split.mask = full_mask;
        best_->n1 = n1;
        best_->n2 = n2;
      }
    }
  }

 private:
  const MergedInstance& merged_;
  const MhpOptions& options_;
  Best* best_;
  MhpStats* stats_;
};

// Angular order about pivot a relative to the reference direction r (an input normal):
// class 0 = same ray as r, 1 = angle in (0, pi), 2 = opposite ray, 3 = angle in (pi, 2 pi).
int AngleClass(const Vec3& a, const Vec3& r, const Vec3& n) {
  const int o = OrientationSign(a, r, n);
  if (o > 0) return 1;
  if (o < 0) return 3;
  return CrossDotSign(a, r, a, n) > 0 ? 0 : 2;
}

}  // namespace

absl::StatusOr<MhpSolution> SolveMhpSweep(const MhpInstance& instance, const StopToken& stop,
                                          const MhpOptions& options) {
  SP_ASSIGN_OR_RETURN(const MergedInstance merged, mhp_internal::MergeInstance(instance));
  SP_CHECK(options.max_exhaustive_on_circle >= 0 && options.max_exhaustive_on_circle <= 40);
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
  CircleEvaluator evaluator(merged, options, &best, &stats);
  std::vector<int> order;
  std::vector<int> cls(u);
  for (int a = 0; a < u; ++a) {
    SP_RETURN_IF_ERROR(stop.Check());
    const Vec3& pa = merged.dirs[a];
    const int ap = merged.antipode[a];
    std::vector<int> pivot_block = {a};
    if (ap >= 0) pivot_block.push_back(ap);
    std::vector<int> antipode_block;
    order.clear();
    for (int j = 0; j < u; ++j) {
      if (j != a && j != ap) order.push_back(j);
    }
    if (order.empty()) {
      // Only a (and its antipode): every circle through a carries everything.
      if (ap < 0 || a < ap) {
        WindowAggregate none_up(nullptr), none_down(nullptr);
        evaluator.Evaluate(a, -1, {pivot_block}, Vec3{}, Vec3{}, &none_up, &none_down);
      }
      continue;
    }
    const Vec3& ref = merged.dirs[order[0]];
    for (int j : order) cls[j] = AngleClass(pa, ref, merged.dirs[j]);
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      if (cls[x] != cls[y]) return cls[x] < cls[y];
      if (cls[x] == 0 || cls[x] == 2) return x < y;  // same ray: keep index order
      const int o = OrientationSign(pa, merged.dirs[x], merged.dirs[y]);
      return o != 0 ? o > 0 : x < y;
    });
    std::vector<Ray> rays;
    for (size_t i = 0; i < order.size(); ++i) {
      const int j = order[i];
      const bool same_ray =
          !rays.empty() && cls[rays.back().members.front()] == cls[j] &&
          (cls[j] == 0 || cls[j] == 2 ||
           OrientationSign(pa, merged.dirs[rays.back().members.front()], merged.dirs[j]) == 0);
      if (!same_ray) rays.push_back({{}, Vec3{}, SphericalPolygon(), j});
      Ray& r = rays.back();
      r.members.push_back(j);
      r.sum += merged.weighted[j];
      r.dual = r.dual.Intersect(merged.duals[j]);
      r.min_index = std::min(r.min_index, j);
    }
    const int g = static_cast<int>(rays.size());
    auto rep = [&](int index) -> const Vec3& { return merged.dirs[rays[index % g].members[0]]; };
    WindowAggregate up(&rays), down(&rays);
    int up_end = 1;    // up window = [s + 1, up_end)
    int down_end = 0;  // next index to push into the down window
    const int pivot_min = ap >= 0 ? std::min(a, ap) : a;
    for (int s = 0; s < g; ++s) {
      if (!up.empty() && up.Front() == s) up.Pop();
      up_end = std::max(up_end, s + 1);
      while (up_end < s + g && OrientationSign(pa, rep(s), rep(up_end)) > 0) up.Push(up_end++);
      const int opposite =
          (up_end < s + g && OrientationSign(pa, rep(s), rep(up_end)) == 0) ? up_end : -1;
      const int down_begin = opposite >= 0 ? up_end + 1 : up_end;
      while (!down.empty() && down.Front() < down_begin) down.Pop();
      down_end = std::max(down_end, down_begin);
      while (down_end < s + g) down.Push(down_end++);
      // Each circle once: from its smallest normal, at the first of its two rays.
      if (opposite >= 0 && opposite % g < s) continue;
      int circle_min = std::min(pivot_min, rays[s].min_index);
      if (opposite >= 0) circle_min = std::min(circle_min, rays[opposite % g].min_index);
      if (circle_min < a) continue;
      std::vector<std::vector<int>> blocks = {{a}, {}, rays[s].members, {}};
      if (ap >= 0) blocks[1] = {ap};
      if (opposite >= 0) blocks[3] = rays[opposite % g].members;
      evaluator.Evaluate(a, rays[s].members[0], blocks, up.Sum(), down.Sum(), &up, &down);
    }
  }
  return mhp_internal::MakeSolution(instance, merged, best, stats);
}

}  // namespace sp
