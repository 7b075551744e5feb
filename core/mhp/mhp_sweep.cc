// The sweep of Tang & Liu 2005, §4.3 (MHP_Point about each pivot), made incremental.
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
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/margins.h"
#include "core/common/parallel_for.h"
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
using mhp_internal::SplitKey;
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

// The pre-sort key of normal `index` in half-plane class `cls` (0..3) at pseudo-angle `angle`
// (in [0, 4)), as one integer: the class, then the angle rounded to a float (the bits of a
// non-negative float order like its value), then the index. Rounding only costs the exact pass
// a few more comparisons.
uint64_t PreSortKey(int cls, double angle, int index) {
  const float rounded = static_cast<float>(angle);
  uint32_t bits;
  std::memcpy(&bits, &rounded, sizeof bits);
  return (static_cast<uint64_t>(cls) << 62) | (static_cast<uint64_t>(bits) << 31) | static_cast<uint32_t>(index);
}

// A circle whose general-dual units need the on-circle search. The pivots' sweep (which may run in
// parallel) keeps it, and the searches then run after it in the serial order, so the node budget
// (MhpOptions::max_branch_nodes) is spent the same way whatever the number of threads.
struct DeferredCircle {
  SplitKey at;  // of the search's first leaf (stage 1)
  int pole_a = -1;
  int pole_b = -1;
  std::vector<int> units;
  Vec3 up_sum;
  Vec3 down_sum;
  std::array<SphericalPolygon, 2> root;  // the off-circle side intersections
};

// What one run of consecutive pivots found.
struct PivotResults {
  Best best;
  MhpStats stats;
  std::vector<DeferredCircle> deferred;  // in the serial order
};

void AddStats(const MhpStats& from, MhpStats* to) {
  to->circles += from.circles;
  to->degenerate_circles += from.degenerate_circles;
  to->truncated_circles += from.truncated_circles;
  to->separable_circles += from.separable_circles;
  to->branch_nodes += from.branch_nodes;
  to->forced += from.forced;
  to->assignments += from.assignments;
  to->evaluated += from.evaluated;
  to->pruned += from.pruned;
}

// The sweep about one pivot after another, with buffers kept across pivots (freeing and regrowing
// them per pivot made glibc return pages to the kernel and fault them back in). Evaluates the
// separable on-circle assignments of every circle (docs/MHP.md, "On-circle normals"): each is a
// valid split, and when every on-circle dual is its normal's hemisphere (or at most three units
// are on the circle) no other assignment can be better; the circles that also need the on-circle
// search are deferred. The off-circle side intersections come from the windows and are built on
// first use (most circles are pruned before they need them).
class PivotSweep {
 public:
  PivotSweep(const MergedInstance& merged, PivotResults* out)
      : merged_(merged), out_(out), up_(&rays_), down_(&rays_), candidates_(merged, &out->best, &out->stats) {}

  void Run(int a);

 private:
  void Evaluate(int pivot, int circle, int pole_a, int pole_b, const Vec3& up_sum, const Vec3& down_sum,
                WindowAggregate* up, WindowAggregate* down);
  void SortAbout(int a);
  int Orient(int x, int y) const;
  // `opposite`: the index of the opposite ray, or -1.
  bool QuickPrune(int a, int s, int opposite, const Vec3& up_sum, const Vec3& down_sum);

  const MergedInstance& merged_;
  PivotResults* out_;
  std::vector<int> order_;
  std::vector<int> cls_;
  std::vector<uint64_t> keyed_;
  // About the current pivot a with reference r = dirs[order_[0]]: v = a x r and w = v x a in
  // doubles, px_[j] = dirs[j] . w and py_[j] = dirs[j] . v (the pseudo-angle's coordinates and
  // the filters of Orient).
  const Vec3* pivot_ = nullptr;
  std::vector<double> px_;
  std::vector<double> py_;
  std::vector<Ray> rays_;
  WindowAggregate up_, down_;
  std::vector<int> on_circle_;
  // Per-circle buffers.
  OnCircle circle_;
  SeparableAssignments separable_;
  std::vector<Separable> all_candidates_;
  std::vector<int> unassigned_;
  CandidateEvaluator candidates_;
};

// `on_circle_`: the unique indices on the circle whose pole is dirs[pole_a] x dirs[pole_b]
// (pole_b = -1: all directions are parallel and any circle through them is meant). `up_sum`,
// `down_sum`, `up`, `down`: the off-circle parts of sides 1 and 2.
void PivotSweep::Evaluate(int pivot, int circle, int pole_a, int pole_b, const Vec3& up_sum, const Vec3& down_sum,
                          WindowAggregate* up, WindowAggregate* down) {
  MhpStats& stats = out_->stats;
  ++stats.circles;
  const size_t k = on_circle_.size();
  if (k >= 3) ++stats.degenerate_circles;
  circle_.Set(merged_, pole_a, pole_b, on_circle_);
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
  if (k >= 4) ++stats.separable_circles;
  candidates_.Evaluate(circle_, root_dual, up_sum, down_sum, circle_.all, all_candidates_, /*sorted=*/true, unassigned_,
                       SplitKey{pivot, circle, 0, 0});
  // Up to three units, the separable list held all 2^k assignments; without general duals the
  // separable ones are provably enough.
  if (circle_.general.empty() || k <= 3) return;
  DeferredCircle d;
  d.at = SplitKey{pivot, circle, 1, 0};
  d.pole_a = pole_a;
  d.pole_b = pole_b;
  d.units = on_circle_;
  d.up_sum = up_sum;
  d.down_sum = down_sum;
  d.root = {root_dual(0), root_dual(1)};
  out_->deferred.push_back(std::move(d));
}

// Sign of det[a, dirs[x], dirs[y]] for the current pivot a, exact. In exact arithmetic it is the
// sign of px_[x] py_[y] - py_[x] px_[y] (the determinant times |v|^2 |a|^-1 > 0, with (w, v, a) a
// positively oriented orthogonal frame). For vectors of norm at most 1 + 4 eps (the normalised
// dirs) px_ and py_ are within 10 eps of their exact values and the 2 x 2 determinant within
// 50 eps of its exact value, so beyond kFilter = 1e-13 (about 450 eps) its sign is exact; below
// it OrientationSign decides.
int PivotSweep::Orient(int x, int y) const {
  constexpr double kFilter = 1e-13;
  const double c = px_[x] * py_[y] - py_[x] * px_[y];
  if (c > kFilter) return 1;
  if (c < -kFilter) return -1;
  return OrientationSign(*pivot_, merged_.dirs[x], merged_.dirs[y]);
}

// Sorts the other normals (except the antipode) by angle about pivot a into order_ and their
// half-plane classes into cls_: by a floating-point angle first, then by insertion with the exact
// comparison. The result is exactly the exact order whatever the rounding, and only near-ties cost
// more than the one exact comparison per neighbour pair (sorting with exact comparisons throughout
// was a third of the sweep's time).
void PivotSweep::SortAbout(int a) {
  const Vec3& pa = merged_.dirs[a];
  const Vec3& ref = merged_.dirs[order_[0]];
  pivot_ = &pa;
  const Vec3 v = Cross(pa, ref);
  const Vec3 w = Cross(v, pa);
  px_.resize(merged_.dirs.size());
  py_.resize(merged_.dirs.size());
  for (int j : order_) {
    px_[j] = Dot(merged_.dirs[j], w);
    py_[j] = Dot(merged_.dirs[j], v);
  }
  // Half-plane classes about a relative to ref: 0 = the ray of ref, 1 = angle in (0, pi), 2 = the
  // opposite ray, 3 = angle in (pi, 2 pi). det[a, ref, n] = n . (a x ref) is py_ up to 7 eps.
  for (int j : order_) {
    const double y = py_[j];
    const int o = y > 1e-14 ? 1 : (y < -1e-14 ? -1 : OrientationSign(pa, ref, merged_.dirs[j]));
    cls_[j] = o > 0 ? 1 : (o < 0 ? 3 : (CrossDotSign(pa, ref, pa, merged_.dirs[j]) > 0 ? 0 : 2));
  }
  auto exact_less = [&](int x, int y) {
    if (cls_[x] != cls_[y]) return cls_[x] < cls_[y];
    if (cls_[x] == 0 || cls_[x] == 2) return x < y;  // same ray: keep index order
    const int o = Orient(x, y);
    return o != 0 ? o > 0 : x < y;
  };
  keyed_.clear();
  for (int j : order_) keyed_.push_back(PreSortKey(cls_[j], PseudoAngle(px_[j], py_[j]), j));
  std::sort(keyed_.begin(), keyed_.end());
  for (size_t i = 0; i < keyed_.size(); ++i) order_[i] = static_cast<int>(keyed_[i] & 0x7fffffffu);
  for (size_t i = 1; i < order_.size(); ++i) {
    const int x = order_[i];
    size_t k = i;
    for (; k > 0 && exact_less(x, order_[k - 1]); --k) order_[k] = order_[k - 1];
    order_[k] = x;
  }
}

// Most circles cannot beat the best split: with at most three units on the circle (every
// assignment is a candidate then), |t1| + |t2| + their total weight bounds every assignment's
// |t1 + s| + |t2 + total - s| >= E, so the circle is skipped before its units are even listed.
// Counts the circle as Evaluate would have (all its 2^k assignments pruned).
bool PivotSweep::QuickPrune(int a, int s, int opposite, const Vec3& up_sum, const Vec3& down_sum) {
  const int ap = merged_.antipode[a];
  size_t k = 1 + (ap >= 0 ? 1 : 0) + rays_[s].members.size();
  double weight = merged_.weight[a] + (ap >= 0 ? merged_.weight[ap] : 0.0) + rays_[s].weight;
  if (opposite >= 0) {
    k += rays_[opposite].members.size();
    weight += rays_[opposite].weight;
  }
  if (k > 3) return false;
  const double bound = PaddedBound(Norm(up_sum) + Norm(down_sum) + weight);
  if (!out_->best.Dominates(bound, SplitKey{a, s, 0, 0})) return false;
  MhpStats& stats = out_->stats;
  ++stats.circles;
  if (k >= 3) ++stats.degenerate_circles;
  stats.assignments += int64_t{1} << k;
  stats.pruned += int64_t{1} << k;
  return true;
}

void PivotSweep::Run(int a) {
  const int u = static_cast<int>(merged_.dirs.size());
  const int ap = merged_.antipode[a];
  order_.clear();
  for (int j = 0; j < u; ++j) {
    if (j != a && j != ap) order_.push_back(j);
  }
  if (order_.empty()) {
    // Only a (and its antipode): every circle through a carries everything.
    if (ap < 0 || a < ap) {
      on_circle_ = {a};
      if (ap >= 0) on_circle_.push_back(ap);
      WindowAggregate none_up(nullptr), none_down(nullptr);
      Evaluate(a, 0, a, -1, Vec3{}, Vec3{}, &none_up, &none_down);
    }
    return;
  }
  cls_.resize(u);
  SortAbout(a);
  // Rays of equal angle; the Ray objects (and their members' buffers) are reused across pivots.
  size_t g = 0;
  for (size_t i = 0; i < order_.size(); ++i) {
    const int j = order_[i];
    const bool same_ray = g > 0 && cls_[rays_[g - 1].members.front()] == cls_[j] &&
                          (cls_[j] == 0 || cls_[j] == 2 || Orient(rays_[g - 1].members.front(), j) == 0);
    if (!same_ray) {
      if (g == rays_.size()) rays_.emplace_back();
      Ray& r = rays_[g++];
      r.members.clear();
      r.sum = Vec3{};
      r.weight = 0.0;
      r.dual = merged_.duals[j];  // = the whole sphere's intersection with it
      r.min_index = j;
    } else {
      rays_[g - 1].dual = rays_[g - 1].dual.Intersect(merged_.duals[j]);
    }
    Ray& r = rays_[g - 1];
    r.members.push_back(j);
    r.sum += merged_.weighted[j];
    r.weight += merged_.weight[j];
    r.min_index = std::min(r.min_index, j);
  }
  rays_.resize(g);
  const int gi = static_cast<int>(g);
  // Ray indices run over the doubled sequence [0, 2 g).
  auto wrap = [gi](int index) { return index < gi ? index : index - gi; };
  auto rep = [&](int index) { return rays_[wrap(index)].members[0]; };
  up_.Reset();
  down_.Reset();
  int up_end = 1;    // up window = [s + 1, up_end)
  int down_end = 0;  // next index to push into the down window
  const int pivot_min = ap >= 0 ? std::min(a, ap) : a;
  for (int s = 0; s < gi; ++s) {
    if (!up_.empty() && up_.Front() == s) up_.Pop();
    up_end = std::max(up_end, s + 1);
    int sign = 0;  // of the first ray not pushed, against ray s
    while (up_end < s + gi && (sign = Orient(rep(s), rep(up_end))) > 0) up_.Push(up_end++);
    const int opposite = (up_end < s + gi && sign == 0) ? up_end : -1;
    const int down_begin = opposite >= 0 ? up_end + 1 : up_end;
    while (!down_.empty() && down_.Front() < down_begin) down_.Pop();
    down_end = std::max(down_end, down_begin);
    while (down_end < s + gi) down_.Push(down_end++);
    // Each circle once: from its smallest normal, at the first of its two rays.
    if (opposite >= 0 && wrap(opposite) < s) continue;
    int circle_min = std::min(pivot_min, rays_[s].min_index);
    if (opposite >= 0) circle_min = std::min(circle_min, rays_[wrap(opposite)].min_index);
    if (circle_min < a) continue;
    const Vec3 up_sum = up_.Sum(), down_sum = down_.Sum();
    if (QuickPrune(a, s, opposite >= 0 ? wrap(opposite) : -1, up_sum, down_sum)) continue;
    on_circle_.assign(1, a);
    if (ap >= 0) on_circle_.push_back(ap);
    on_circle_.insert(on_circle_.end(), rays_[s].members.begin(), rays_[s].members.end());
    if (opposite >= 0) {
      const std::vector<int>& o = rays_[wrap(opposite)].members;
      on_circle_.insert(on_circle_.end(), o.begin(), o.end());
    }
    Evaluate(a, s, a, rays_[s].members[0], up_sum, down_sum, &up_, &down_);
  }
}

// The on-circle searches of the deferred circles, in the serial order, against `best` (the best
// separable split of every circle); updates it and `stats`.
absl::Status SearchDeferred(const MergedInstance& merged, const MhpOptions& options,
                            const std::vector<DeferredCircle>& deferred, const StopToken& stop, Best* best,
                            MhpStats* stats) {
  CandidateEvaluator candidates(merged, best, stats);
  OnCircleSearch search(merged, options, &candidates, best, stats);
  OnCircle circle;
  SeparableAssignments separable;
  std::vector<Separable> hemi_candidates;
  for (const DeferredCircle& d : deferred) {
    SP_RETURN_IF_ERROR(stop.Check());
    if (stats->branch_nodes >= options.max_branch_nodes) {
      ++stats->truncated_circles;  // budget spent on earlier circles: separable ones only
      continue;
    }
    if (d.root[0].IsEmpty() || d.root[1].IsEmpty()) continue;  // nothing fits
    circle.Set(merged, d.pole_a, d.pole_b, d.units);
    Vec3 total;
    separable.Enumerate(circle.order, circle.weighted, circle.hemi, &hemi_candidates, &total);
    bool truncated = false;
    SP_RETURN_IF_ERROR(search.Run(circle, d.root, d.up_sum, d.down_sum, hemi_candidates, stop, d.at, &truncated));
    if (truncated) ++stats->truncated_circles;
  }
  return absl::OkStatus();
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
  // Runs of consecutive pivots, each with its own best; `shared` lets them prune by each other's
  // E (docs/MHP.md, "The parallel sweep"). Results are kept by their first pivot and merged in
  // pivot order, so the answer is the serial order's first best whatever ran where.
  std::atomic<double> shared{-std::numeric_limits<double>::infinity()};
  std::vector<std::unique_ptr<PivotResults>> runs(u);
  auto sweep = [&](size_t begin, size_t end) {
    auto results = std::make_unique<PivotResults>();
    results->best.shared = &shared;
    PivotSweep pivots(merged, results.get());
    for (size_t a = begin; a < end && !stop.StopRequested(); ++a) pivots.Run(static_cast<int>(a));
    runs[begin] = std::move(results);
  };
  if (options.parallel) {
    SP_RETURN_IF_ERROR(ParallelForChunks(static_cast<size_t>(u), /*grain=*/4, stop, sweep));
  } else {
    sweep(0, static_cast<size_t>(u));
  }
  SP_RETURN_IF_ERROR(stop.Check());  // a run may have stopped early
  std::vector<DeferredCircle> deferred;
  for (std::unique_ptr<PivotResults>& run : runs) {
    if (run == nullptr) continue;
    AddStats(run->stats, &stats);
    if (run->best.feasible && best.IsBeatenBy(run->best.objective, run->best.key)) best = std::move(run->best);
    for (DeferredCircle& d : run->deferred) deferred.push_back(std::move(d));
    run.reset();
  }
  best.shared = nullptr;
  SP_RETURN_IF_ERROR(SearchDeferred(merged, options, deferred, stop, &best, &stats));
  MhpSolution solution = mhp_internal::MakeSolution(instance, merged, best, stats);
  solution.proven_optimal = stats.truncated_circles == 0;
  if (!solution.feasible && !solution.proven_optimal) {
    solution.reason = absl::StrCat("no feasible split found before the on-circle search reached max_branch_nodes (",
                                   options.max_branch_nodes, "); infeasibility is not proven");
  }
  return solution;
}

}  // namespace sp
