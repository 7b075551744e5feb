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
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/mhp/circle_candidates.h"
#include "core/mhp/merged_instance.h"
#include "core/mhp/mhp.h"
#include "core/mhp/on_circle_search.h"
#include "core/mhp/separable_assignments.h"
#include "core/mhp/sliding_window.h"
#include "core/spherical/exact_predicates.h"

namespace sp {

using mhp_internal::Best;
using mhp_internal::CandidateEvaluator;
using mhp_internal::MergedInstance;
using mhp_internal::OnCircle;
using mhp_internal::OnCircleSearch;
using mhp_internal::Ray;
using mhp_internal::Separable;
using mhp_internal::SeparableAssignments;
using mhp_internal::SideBase;
using mhp_internal::WindowAggregate;

namespace {

// A monotone stand-in for atan2(y, x) in [0, 4) (no trigonometry): only pre-sorts, the exact
// comparison decides.
double PseudoAngle(double x, double y) {
  const double s = std::fabs(x) + std::fabs(y);
  if (!(s > 0.0)) return 0.0;
  if (y >= 0) return x >= 0 ? y / s : 1.0 - x / s;
  return x < 0 ? 2.0 - y / s : 3.0 + x / s;
}

struct KeyedNormal {
  int cls;
  double key;
  int index;
  bool operator<(const KeyedNormal& o) const {
    if (cls != o.cls) return cls < o.cls;
    return key != o.key ? key < o.key : index < o.index;
  }
};

// Evaluates the on-circle assignments of one circle that can be optimal (docs/MHP.md,
// "On-circle normals" and "On-circle search"): first the separable ones (SeparableAssignments),
// every one a valid split, and when every on-circle dual is its normal's hemisphere no other
// assignment can be better; when some duals are general polygons, the branch and bound of
// OnCircleSearch then assigns those exactly. The off-circle side intersections come from the
// sweep's windows and are built on first use (most circles are pruned before they need them).
class CircleEvaluator {
 public:
  CircleEvaluator(const MergedInstance& merged, const MhpOptions& options, Best* best, MhpStats* stats)
      : options_(options),
        stats_(stats),
        merged_(merged),
        candidates_(merged, best, stats),
        search_(merged, options, &candidates_, best, stats) {}

  // `on_circle`: the unique indices on the circle whose pole is dirs[pole_a] x dirs[pole_b]
  // (pole_b = -1: all directions are parallel and any circle through them is meant).
  // `up_sum`, `down_sum`, `up`, `down`: the off-circle parts of sides 1 and 2.
  absl::Status Evaluate(int pole_a, int pole_b, const std::vector<int>& on_circle, const Vec3& up_sum,
                        const Vec3& down_sum, WindowAggregate* up, WindowAggregate* down, const StopToken& stop) {
    ++stats_->circles;
    const size_t k = on_circle.size();
    if (k >= 3) ++stats_->degenerate_circles;
    circle_.Set(merged_, pole_a, pole_b, on_circle);
    std::array<SphericalPolygon, 2> root;
    std::array<bool, 2> root_ready = {false, false};
    const SideBase root_dual = [&](int side) -> const SphericalPolygon& {
      if (!root_ready[side]) {
        root[side] = side == 0 ? up->Dual() : down->Dual();
        root_ready[side] = true;
      }
      return root[side];
    };
    unassigned_.assign(k, -1);
    Vec3 total;
    separable_.Enumerate(circle_.order, circle_.weighted, circle_.all, &all_candidates_, &total);
    if (k >= 4) ++stats_->separable_circles;
    candidates_.Evaluate(circle_, root_dual, up_sum, down_sum, circle_.all, all_candidates_, /*sorted=*/true,
                         unassigned_);
    // Up to three units, the separable list held all 2^k assignments; without general duals the
    // separable ones are provably enough.
    if (circle_.general.empty() || k <= 3) return absl::OkStatus();
    if (stats_->branch_nodes >= options_.max_branch_nodes) {
      ++stats_->truncated_circles;  // budget spent on earlier circles: separable ones only
      return absl::OkStatus();
    }
    separable_.Enumerate(circle_.order, circle_.weighted, circle_.hemi, &hemi_candidates_, &total);
    std::array<SphericalPolygon, 2> sides = {root_dual(0), root_dual(1)};
    if (sides[0].IsEmpty() || sides[1].IsEmpty()) return absl::OkStatus();  // nothing fits
    bool truncated = false;
    SP_RETURN_IF_ERROR(search_.Run(circle_, std::move(sides), up_sum, down_sum, hemi_candidates_, stop, &truncated));
    if (truncated) ++stats_->truncated_circles;
    return absl::OkStatus();
  }

 private:
  const MhpOptions& options_;
  MhpStats* stats_;
  const MergedInstance& merged_;
  // Per-circle buffers, reused across circles.
  OnCircle circle_;
  SeparableAssignments separable_;
  std::vector<Separable> all_candidates_;
  std::vector<Separable> hemi_candidates_;
  std::vector<int> unassigned_;
  CandidateEvaluator candidates_;
  OnCircleSearch search_;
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
  if (options.max_branch_nodes < 0) {
    return absl::InvalidArgumentError(absl::StrCat("max_branch_nodes: negative (", options.max_branch_nodes, ")"));
  }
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
  std::vector<int> on_circle;
  std::vector<int> cls(u);
  std::vector<KeyedNormal> keyed;
  std::vector<Ray> rays;
  WindowAggregate up(&rays), down(&rays);
  for (int a = 0; a < u; ++a) {
    SP_RETURN_IF_ERROR(stop.Check());
    const Vec3& pa = merged.dirs[a];
    const int ap = merged.antipode[a];
    std::vector<int> pivot_block = {a};
    if (ap >= 0) pivot_block.push_back(ap);
    order.clear();
    for (int j = 0; j < u; ++j) {
      if (j != a && j != ap) order.push_back(j);
    }
    if (order.empty()) {
      // Only a (and its antipode): every circle through a carries everything.
      if (ap < 0 || a < ap) {
        WindowAggregate none_up(nullptr), none_down(nullptr);
        SP_RETURN_IF_ERROR(evaluator.Evaluate(a, -1, pivot_block, Vec3{}, Vec3{}, &none_up, &none_down, stop));
      }
      continue;
    }
    const Vec3& ref = merged.dirs[order[0]];
    for (int j : order) cls[j] = AngleClass(pa, ref, merged.dirs[j]);
    auto exact_less = [&](int x, int y) {
      if (cls[x] != cls[y]) return cls[x] < cls[y];
      if (cls[x] == 0 || cls[x] == 2) return x < y;  // same ray: keep index order
      const int o = OrientationSign(pa, merged.dirs[x], merged.dirs[y]);
      return o != 0 ? o > 0 : x < y;
    };
    // Sorted by a floating-point angle first, then by insertion with the exact comparison: the
    // result is exactly the exact order whatever the rounding, and only near-ties cost more than
    // the one exact comparison per neighbour pair (sorting with exact comparisons throughout was
    // a third of the sweep's time).
    {
      const Vec3 v = Cross(pa, ref);
      const Vec3 w = Cross(v, pa);
      keyed.clear();
      for (int j : order) {
        keyed.push_back({cls[j], PseudoAngle(Dot(merged.dirs[j], w), Dot(merged.dirs[j], v)), j});
      }
      std::sort(keyed.begin(), keyed.end());
      for (size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].index;
      for (size_t i = 1; i < order.size(); ++i) {
        const int x = order[i];
        size_t k = i;
        for (; k > 0 && exact_less(x, order[k - 1]); --k) order[k] = order[k - 1];
        order[k] = x;
      }
    }
    rays.clear();  // keeps its buffer across pivots (see WindowAggregate::Reset)
    for (size_t i = 0; i < order.size(); ++i) {
      const int j = order[i];
      const bool same_ray = !rays.empty() && cls[rays.back().members.front()] == cls[j] &&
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
    up.Reset();
    down.Reset();
    int up_end = 1;    // up window = [s + 1, up_end)
    int down_end = 0;  // next index to push into the down window
    const int pivot_min = ap >= 0 ? std::min(a, ap) : a;
    for (int s = 0; s < g; ++s) {
      if (!up.empty() && up.Front() == s) up.Pop();
      up_end = std::max(up_end, s + 1);
      while (up_end < s + g && OrientationSign(pa, rep(s), rep(up_end)) > 0) up.Push(up_end++);
      const int opposite = (up_end < s + g && OrientationSign(pa, rep(s), rep(up_end)) == 0) ? up_end : -1;
      const int down_begin = opposite >= 0 ? up_end + 1 : up_end;
      while (!down.empty() && down.Front() < down_begin) down.Pop();
      down_end = std::max(down_end, down_begin);
      while (down_end < s + g) down.Push(down_end++);
      // Each circle once: from its smallest normal, at the first of its two rays.
      if (opposite >= 0 && opposite % g < s) continue;
      int circle_min = std::min(pivot_min, rays[s].min_index);
      if (opposite >= 0) circle_min = std::min(circle_min, rays[opposite % g].min_index);
      if (circle_min < a) continue;
      on_circle = pivot_block;
      on_circle.insert(on_circle.end(), rays[s].members.begin(), rays[s].members.end());
      if (opposite >= 0) {
        const std::vector<int>& o = rays[opposite % g].members;
        on_circle.insert(on_circle.end(), o.begin(), o.end());
      }
      SP_RETURN_IF_ERROR(evaluator.Evaluate(a, rays[s].members[0], on_circle, up.Sum(), down.Sum(), &up, &down, stop));
    }
  }
  MhpSolution solution = mhp_internal::MakeSolution(instance, merged, best, stats);
  solution.proven_optimal = stats.truncated_circles == 0;
  if (!solution.feasible && !solution.proven_optimal) {
    solution.reason = absl::StrCat("no feasible split found before the on-circle search reached max_branch_nodes (",
                                   options.max_branch_nodes, "); infeasibility is not proven");
  }
  return solution;
}

}  // namespace sp
