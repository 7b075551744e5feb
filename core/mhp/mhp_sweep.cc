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
#include "core/mhp/merged_instance.h"
#include "core/mhp/mhp.h"
#include "core/spherical/exact_predicates.h"

namespace sp {

using mhp_internal::Best;
using mhp_internal::MergedInstance;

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

  // Empties the window for the next pivot, keeping the buffers: freeing and regrowing them per
  // pivot made glibc return pages to the kernel and fault them back in (16 % of the time).
  void Reset() {
    front_.clear();
    front_ready_ = 0;
    back_.clear();
    back_ready_ = 0;
    back_sum_ = Vec3{};
    back_dual_ = SphericalPolygon();
  }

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
      e.dual = front_ready_ == 0 ? ray(e.index).dual : ray(e.index).dual.Intersect(front_[front_ready_ - 1].dual);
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

// Evaluates the on-circle assignments of one circle that can be optimal (docs/MHP.md,
// "On-circle normals" and "On-circle search"). A line through the origin in the circle's plane
// that puts the normals on its positive side on side 1 (the at most two on the line go either
// way) gives a separable assignment; there are O(k) of them. They are evaluated first: every
// one is a valid split, and when every on-circle dual is its normal's hemisphere no other
// assignment can be better. When some duals are general polygons, a depth-first branch and
// bound then assigns those exactly, with the separable assignments of the hemisphere-dual ones
// at each leaf. A node is only ever cut by an empty side intersection or by an upper bound on
// every completion that does not beat the best E found so far.
class CircleEvaluator {
 public:
  CircleEvaluator(const MergedInstance& merged, const MhpOptions& options, Best* best, MhpStats* stats)
      : merged_(merged), options_(options), best_(best), stats_(stats) {}

  // `on_circle`: the unique indices on the circle whose pole is dirs[pole_a] x dirs[pole_b]
  // (pole_b = -1: all directions are parallel and any circle through them is meant).
  // `up_sum`, `down_sum`, `up`, `down`: the off-circle parts of sides 1 and 2.
  absl::Status Evaluate(int pole_a, int pole_b, const std::vector<int>& on_circle, const Vec3& up_sum,
                        const Vec3& down_sum, WindowAggregate* up, WindowAggregate* down, const StopToken& stop) {
    ++stats_->circles;
    const size_t k = on_circle.size();
    if (k >= 3) ++stats_->degenerate_circles;
    pole_a_ = pole_a;
    pole_b_ = pole_b;
    up_ = up;
    down_ = down;
    stop_ = &stop;
    units_ = on_circle;
    general_.clear();
    hemi_.clear();
    all_.clear();
    for (size_t p = 0; p < k; ++p) {
      (merged_.hemisphere_dual[units_[p]] ? hemi_ : general_).push_back(p);
      all_.push_back(p);
    }
    root_ready_ = {false, false};
    assigned_.assign(k, -1);
    BuildOrientation();
    BuildAngularOrder();
    in_set_.assign(k, 1);
    Vec3 total;
    SeparableOf(all_, &candidates_, &total);
    if (k >= 4) ++stats_->separable_circles;
    EvaluateCandidates(nullptr, up_sum, down_sum, all_, candidates_, /*sorted=*/true);
    // Up to three units, SeparableOf listed all 2^k assignments; without general duals the
    // separable ones are provably enough.
    if (general_.empty() || k <= 3) return absl::OkStatus();
    if (stats_->branch_nodes >= options_.max_branch_nodes) {
      ++stats_->truncated_circles;  // budget spent on earlier circles: separable ones only
      return absl::OkStatus();
    }
    for (size_t p : general_) in_set_[p] = 0;
    SeparableOf(hemi_, &hemi_candidates_, &total);
    Node root;
    root.c = {RootDual(0), RootDual(1)};
    if (root.c[0].IsEmpty() || root.c[1].IsEmpty()) return absl::OkStatus();  // nothing fits
    root.t = {up_sum, down_sum};
    root.free = general_;
    budget_hit_ = false;
    SP_RETURN_IF_ERROR(Search(std::move(root)));
    if (budget_hit_) ++stats_->truncated_circles;
    return absl::OkStatus();
  }

 private:
  // orient_[x * k + y] = sign of (u_x x u_y) . pole for on-circle units x, y: their angular
  // order in the circle's plane, exact because the pole is dirs[a] x dirs[b] (Binet-Cauchy, no
  // constructed vector). Only needed (and only defined: pole_b >= 0) for four or more units.
  void BuildOrientation() {
    const size_t k = units_.size();
    orient_.assign(k * k, 0);
    if (k < 4) return;
    SP_CHECK(pole_b_ >= 0);
    for (size_t x = 0; x < k; ++x) {
      for (size_t y = x + 1; y < k; ++y) {
        const int o = CrossDotSign(merged_.dirs[units_[x]], merged_.dirs[units_[y]], merged_.dirs[pole_a_],
                                   merged_.dirs[pole_b_]);
        orient_[x * k + y] = static_cast<int8_t>(o);
        orient_[y * k + x] = static_cast<int8_t>(-o);
      }
    }
  }

  // The cyclic angular order of the units in the circle's plane (positions into units_):
  // half-planes relative to unit 0, then orientation. Needs orient_ (four or more units).
  void BuildAngularOrder() {
    const size_t k = units_.size();
    order_.clear();
    if (k < 4) return;
    std::vector<int> cls(k);
    for (size_t y = 0; y < k; ++y) {
      const int o = orient_[y];                             // row of unit 0
      cls[y] = y == 0 ? 0 : (o > 0 ? 1 : (o < 0 ? 3 : 2));  // 2: the antipode of unit 0
    }
    for (size_t y = 0; y < k; ++y) order_.push_back(y);
    std::sort(order_.begin(), order_.end(), [&](size_t x, size_t y) {
      if (cls[x] != cls[y]) return cls[x] < cls[y];
      return orient_[x * k + y] > 0;  // same open half-plane: counter-clockwise first
    });
  }

  // The separable assignments of the units in `set` (positions into units_, each flagged in
  // in_set_): all 2^n for n <= 3 (each is separable for n <= 2 anyway), else for each unit i,
  // the open half-plane left or right of the line through i with every choice for the units on
  // that line (i and its antipode, if present); O(n) in all, by prefix sums over the angular
  // order. Each candidate carries its side-1 sum; its flags come from FlagsOf. May repeat.
  struct Separable {
    Vec3 s1;          // sum of weighted normals put on side 1
    size_t line;      // unit on the line (SIZE_MAX: n <= 3, `ties` is the whole mask)
    int open_side;    // +1: left of the line on side 1, -1: right
    uint32_t ties;    // bit 0: unit `line` on side 1, bit 1: its antipode on side 1
    size_t antipode;  // position of the antipode of `line` in units_, or SIZE_MAX
  };
  void SeparableOf(const std::vector<size_t>& set, std::vector<Separable>* out, Vec3* total) {
    out->clear();
    *total = Vec3{};
    for (size_t p : set) *total += W(p);
    const size_t n = set.size();
    if (n <= 3) {
      for (uint32_t mask = 0; mask < (1u << n); ++mask) {
        Vec3 s1;
        for (size_t q = 0; q < n; ++q) {
          if ((mask >> q) & 1) s1 += W(set[q]);
        }
        out->push_back({s1, SIZE_MAX, 0, mask, SIZE_MAX});
      }
      return;
    }
    const size_t k = units_.size();
    sorted_.clear();
    for (size_t p : order_) {
      if (in_set_[p]) sorted_.push_back(p);
    }
    SP_CHECK(sorted_.size() == n);
    prefix_.assign(2 * n + 1, Vec3{});
    for (size_t q = 0; q < 2 * n; ++q) prefix_[q + 1] = prefix_[q] + W(sorted_[q % n]);
    size_t end = 1;
    for (size_t a = 0; a < n; ++a) {
      const size_t i = sorted_[a];
      const int8_t* row = &orient_[i * k];
      end = std::max(end, a + 1);
      while (end < a + n && row[sorted_[end % n]] > 0) ++end;
      const Vec3 left = prefix_[end] - prefix_[a + 1];
      size_t antipode = SIZE_MAX;
      if (end < a + n && row[sorted_[end % n]] == 0) antipode = sorted_[end % n];
      const Vec3 on_line = antipode == SIZE_MAX ? W(i) : W(i) + W(antipode);
      const Vec3 right = *total - left - on_line;
      const uint32_t tie_masks = antipode == SIZE_MAX ? 2 : 4;
      for (int open_side = -1; open_side <= 1; open_side += 2) {
        for (uint32_t t = 0; t < tie_masks; ++t) {
          Vec3 s1 = open_side > 0 ? left : right;
          if (t & 1) s1 += W(i);
          if (t & 2) s1 += W(antipode);
          out->push_back({s1, i, open_side, t, antipode});
        }
      }
    }
  }

  // Side-1 flags over `set` of a candidate from SeparableOf(set).
  void FlagsOf(const std::vector<size_t>& set, const Separable& c, std::vector<uint8_t>* flags) {
    const size_t n = set.size();
    flags->assign(n, 0);
    if (c.line == SIZE_MAX) {
      for (size_t q = 0; q < n; ++q) (*flags)[q] = (c.ties >> q) & 1;
      return;
    }
    const int8_t* row = &orient_[c.line * units_.size()];
    for (size_t q = 0; q < n; ++q) {
      const size_t p = set[q];
      if (p == c.line) {
        (*flags)[q] = c.ties & 1;
      } else if (p == c.antipode) {
        (*flags)[q] = (c.ties >> 1) & 1;
      } else {
        (*flags)[q] = row[p] == c.open_side ? 1 : 0;
      }
    }
  }

  const Vec3& W(size_t position) const { return merged_.weighted[units_[position]]; }

  // One node of the on-circle search: the general units outside `free` are assigned (their
  // sides in assigned_), `c` and `t` are the side intersections and sums with them applied.
  struct Node {
    std::array<SphericalPolygon, 2> c;
    std::array<Vec3, 2> t;
    std::vector<size_t> free;  // positions into units_ of the unassigned general units
    // Per free unit (aligned with `free`): c[s] ∩ its dual; per hemisphere-dual unit (aligned
    // with hemi_): whether it fits side s. Valid for side s when fresh[s]: a child changes one
    // side only, so it inherits the other side's intersections (half the polygon work).
    std::vector<std::array<SphericalPolygon, 2>> inter;
    std::vector<std::array<bool, 2>> hemi_fits;
    std::array<bool, 2> fresh = {false, false};
  };

  // assigned_ is not undone on backtracking: on every root-to-leaf path each general unit is
  // assigned exactly once before the leaf reads it.
  absl::Status Search(Node node) {
    if (stats_->branch_nodes >= options_.max_branch_nodes) {
      budget_hit_ = true;
      return absl::OkStatus();
    }
    ++stats_->branch_nodes;
    if ((stats_->branch_nodes & 1023) == 0) SP_RETURN_IF_ERROR(stop_->Check());
    // The cheapest bound first: most nodes of a circle that cannot win die here.
    if (best_->feasible && ZonotopeBound(node) <= best_->objective) {
      ++stats_->pruned;
      return absl::OkStatus();
    }
    if (!Propagate(&node)) return absl::OkStatus();
    // Support-function bound: for every completion N_s lies in c[s] and a unit u that joins
    // side s puts N_s in c[s] ∩ dual(u), so
    //   E <= h_c1(t1) + h_c2(t2) + sum over unassigned u of max_s h_{c_s ∩ dual(u)}(w_u n_u),
    // with h_C(x) = max over N in C of N . x (a sum's h is at most the sum of h's). A
    // hemisphere dual only requires N . n_u >= 0, so its term is h_{c_s}(w_u n_u) on each side
    // it fits.
    double bound = Support(node.c[0], node.t[0]) + Support(node.c[1], node.t[1]);
    double scale = Norm(node.t[0]) + Norm(node.t[1]);
    prefer_.clear();
    gap_.clear();
    for (size_t q = 0; q < node.free.size(); ++q) {
      const size_t p = node.free[q];
      const double a = Support(node.inter[q][0], W(p));
      const double b = Support(node.inter[q][1], W(p));
      bound += std::max(a, b);
      scale += merged_.weight[units_[p]];
      prefer_.push_back(a >= b ? 0 : 1);
      gap_.push_back(std::fabs(a - b));
    }
    for (size_t h = 0; h < hemi_.size(); ++h) {
      const size_t p = hemi_[h];
      double term = -std::numeric_limits<double>::infinity();
      for (int s = 0; s < 2; ++s) {
        if (node.hemi_fits[h][s]) term = std::max(term, Support(node.c[s], W(p)));
      }
      bound += term;
      scale += merged_.weight[units_[p]];
    }
    // Rounded support values are at most a few ulps of `scale` below the true ones.
    const double slack = 1e-12 * scale;
    if (best_->feasible && bound + slack <= best_->objective) {
      ++stats_->pruned;
      return absl::OkStatus();
    }
    if (best_->feasible && !SupportZonotopeBoundBeatsBest(node, slack)) {
      ++stats_->pruned;
      return absl::OkStatus();
    }
    if (node.free.empty()) {
      EvaluateCandidates(&node.c, node.t[0], node.t[1], hemi_, hemi_candidates_,
                         /*sorted=*/false);
      return absl::OkStatus();
    }
    // Branch on the unit whose support terms differ most between the sides (weight breaks
    // ties): its other side is the likelier to be cut at once, and committing it shrinks a side
    // intersection, which tightens every bound below. The preferred side goes first, so good
    // incumbents come early.
    size_t pick = 0;
    for (size_t q = 1; q < node.free.size(); ++q) {
      const double gap_q = gap_[q], gap_pick = gap_[pick];
      const double w_q = merged_.weight[units_[node.free[q]]];
      const double w_pick = merged_.weight[units_[node.free[pick]]];
      if (gap_q > gap_pick || (gap_q == gap_pick && w_q > w_pick)) pick = q;
    }
    const int first = prefer_[pick];
    for (int side : {first, 1 - first}) {
      Node child = node;
      Assign(&child, pick, side, node.inter[pick][side]);
      SP_RETURN_IF_ERROR(Search(std::move(child)));
      if (budget_hit_) break;
    }
    return absl::OkStatus();
  }

  // Assigns node->free[q] to `side`; `side_dual` is node->c[side] ∩ the unit's dual.
  void Assign(Node* node, size_t q, int side, SphericalPolygon side_dual) {
    const size_t p = node->free[q];
    assigned_[p] = side;
    node->c[side] = std::move(side_dual);
    node->t[side] += W(p);
    node->free.erase(node->free.begin() + static_cast<std::ptrdiff_t>(q));
    if (q < node->inter.size()) {
      node->inter.erase(node->inter.begin() + static_cast<std::ptrdiff_t>(q));
    }
    node->fresh[side] = false;
  }

  // Unit propagation: a free unit whose dual misses one side's intersection must join the other
  // side (intersections only shrink below this node); one that misses both cuts the node, and so
  // does a hemisphere-dual unit that fits neither side. Repeated until nothing is forced. On
  // true, node->inter and node->hemi_fits are valid for both sides, every inter non-empty.
  bool Propagate(Node* node) {
    node->inter.resize(node->free.size());
    node->hemi_fits.resize(hemi_.size());
    while (!node->fresh[0] || !node->fresh[1]) {
      const std::array<bool, 2> redo = {!node->fresh[0], !node->fresh[1]};
      node->fresh = {true, true};  // Assign clears a side it changes: another pass
      for (size_t q = 0; q < node->free.size();) {
        const SphericalPolygon& dual = merged_.duals[units_[node->free[q]]];
        std::array<SphericalPolygon, 2>& x = node->inter[q];
        for (int s = 0; s < 2; ++s) {
          if (redo[s]) x[s] = node->c[s].Intersect(dual);
        }
        if (x[0].IsEmpty() && x[1].IsEmpty()) return false;
        if (x[0].IsEmpty() || x[1].IsEmpty()) {
          const int side = x[0].IsEmpty() ? 1 : 0;
          // Not redone in this pass, x[side] predates any unit forced to `side` earlier in it.
          SphericalPolygon side_dual = redo[side] ? std::move(x[side]) : node->c[side].Intersect(dual);
          if (side_dual.IsEmpty()) return false;
          Assign(node, q, side, std::move(side_dual));
          ++stats_->forced;
          continue;
        }
        ++q;
      }
      for (size_t h = 0; h < hemi_.size(); ++h) {
        const Vec3& n = merged_.dirs[units_[hemi_[h]]];
        for (int s = 0; s < 2; ++s) {
          if (redo[s]) node->hemi_fits[h][s] = !node->c[s].Clip(n).IsEmpty();
        }
        if (!node->hemi_fits[h][0] && !node->hemi_fits[h][1]) return false;
      }
    }
    return true;
  }

  // h_C(x) = max over N in C of N . x, for a non-empty C (Appendix B's optimum).
  static double Support(const SphericalPolygon& c, const Vec3& x) {
    if (x.x == 0.0 && x.y == 0.0 && x.z == 0.0) return 0.0;
    const std::optional<Vec3> n = c.ClosestPoint(x);
    SP_CHECK(n.has_value());
    return Dot(*n, x);
  }

  // Flags the node's unassigned units (free general ones and every hemisphere-dual one) in
  // in_set_ and lists them in remaining_.
  void SetRemaining(const Node& node) {
    for (size_t p : general_) in_set_[p] = 0;
    for (size_t p : node.free) in_set_[p] = 1;
    remaining_ = node.free;
    remaining_.insert(remaining_.end(), hemi_.begin(), hemi_.end());
  }

  // Upper bound on E over every completion of a node: the unassigned units R add s_S to side 1
  // and s_R - s_S to side 2, and E <= |t1 + s_S| + |t2 + s_R - s_S|, a convex function of s_S.
  // Its maximum over all subsets S is attained at a vertex of the zonotope of R, i.e. at a
  // separable S. A small relative margin absorbs the rounding of the norms.
  double ZonotopeBound(const Node& node) {
    SetRemaining(node);
    Vec3 total;
    SeparableOf(remaining_, &bound_candidates_, &total);
    double bound = 0.0;
    for (const Separable& c : bound_candidates_) {
      bound = std::max(bound, Norm(node.t[0] + c.s1) + Norm(node.t[1] + total - c.s1));
    }
    return bound * (1.0 + 1e-12);
  }

  // The same argument with h_c1, h_c2 in place of the norms (support functions are convex
  // too): E <= max over separable S of h_c1(t1 + s_S) + h_c2(t2 + s_R - s_S). Only decides
  // whether that beats the best E: candidates in decreasing |.| + |.| (an upper bound of each
  // term), stopping at the first that beats it or once |.| + |.| no longer can.
  bool SupportZonotopeBoundBeatsBest(const Node& node, double slack) {
    SetRemaining(node);
    Vec3 total;
    SeparableOf(remaining_, &bound_candidates_, &total);
    bound_order_.clear();
    for (size_t c = 0; c < bound_candidates_.size(); ++c) {
      const Vec3& s1 = bound_candidates_[c].s1;
      bound_order_.push_back({Norm(node.t[0] + s1) + Norm(node.t[1] + total - s1), Vec3{}, Vec3{}, c});
    }
    std::sort(bound_order_.begin(), bound_order_.end(), [](const Scored& x, const Scored& y) {
      return x.bound != y.bound ? x.bound > y.bound : x.index < y.index;
    });
    for (const Scored& o : bound_order_) {
      if (o.bound * (1.0 + 1e-12) + slack <= best_->objective) return false;
      const Vec3& s1 = bound_candidates_[o.index].s1;
      const double h = Support(node.c[0], node.t[0] + s1) + Support(node.c[1], node.t[1] + total - s1);
      if (h + slack > best_->objective) return true;
    }
    return false;
  }

  // The off-circle part of a side's dual intersection, built on first use (most circles are
  // pruned before they need it).
  const SphericalPolygon& RootDual(int side) {
    if (!root_ready_[side]) {
      root_[side] = side == 0 ? up_->Dual() : down_->Dual();
      root_ready_[side] = true;
    }
    return root_[side];
  }

  // Evaluates the assignments `candidates` (from SeparableOf(set)) on top of the side
  // intersections `base` (nullptr: the circle's off-circle parts) and sums t1, t2; the general
  // units outside `set` are on the sides in assigned_. E of a side is at most |t| (N is a unit
  // vector), so a candidate whose |t1| + |t2| does not beat the best E is skipped; `sorted`:
  // most promising first, so that once the best E reaches the next candidate's bound the rest
  // are pruned at once.
  void EvaluateCandidates(const std::array<SphericalPolygon, 2>* base, const Vec3& t1_base, const Vec3& t2_base,
                          const std::vector<size_t>& set, const std::vector<Separable>& candidates, bool sorted) {
    scored_.clear();
    Vec3 total;
    for (size_t p : set) total += W(p);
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
    // The side intersections every candidate adds to; looked at only once a candidate survives
    // the bound (RootDual is computed on first use).
    auto side_base = [&](int side) -> const SphericalPolygon& {
      return base != nullptr ? (*base)[side] : RootDual(side);
    };
    int base_empty = -1;  // not known yet
    for (size_t r = 0; r < scored_.size(); ++r) {
      if (best_->feasible && scored_[r].bound <= best_->objective) {
        if (sorted) {
          stats_->pruned += static_cast<int64_t>(scored_.size() - r);  // the rest too
          break;
        }
        ++stats_->pruned;
        continue;
      }
      // Every assignment only adds constraints to the node's two side intersections: when one
      // of them is already empty (most circles of an infeasible instance), none is feasible.
      if (base_empty < 0) base_empty = side_base(0).IsEmpty() || side_base(1).IsEmpty() ? 1 : 0;
      if (base_empty != 0) break;
      ++stats_->evaluated;
      FlagsOf(set, candidates[scored_[r].index], &flags_);
      const std::vector<uint8_t>& flags = flags_;
      double e[2];
      Vec3 n[2];
      bool feasible = true;
      for (int side = 0; side < 2 && feasible; ++side) {
        SphericalPolygon c = side_base(side);
        for (size_t q = 0; q < set.size() && !c.IsEmpty(); ++q) {
          if ((flags[q] != 0) != (side == 0)) continue;
          const int j = units_[set[q]];
          // A hemisphere dual is a clip by the unit's own direction.
          c = merged_.hemisphere_dual[j] ? c.Clip(merged_.dirs[j]) : c.Intersect(merged_.duals[j]);
        }
        feasible = mhp_internal::SideOptimum(c, side == 0 ? scored_[r].t1 : scored_[r].t2, &e[side], &n[side]);
      }
      if (!feasible) continue;
      if (!best_->feasible || e[0] + e[1] > best_->objective) {
        best_->feasible = true;
        best_->objective = e[0] + e[1];
        best_->split.a = pole_a_;
        best_->split.b = pole_b_;
        best_->split.on_circle = units_;
        best_->split.on_side1.assign(units_.size(), 0);
        for (size_t p = 0; p < units_.size(); ++p) best_->split.on_side1[p] = assigned_[p] == 0;
        for (size_t q = 0; q < set.size(); ++q) best_->split.on_side1[set[q]] = flags[q];
        best_->n1 = n[0];
        best_->n2 = n[1];
      }
    }
  }

  const MergedInstance& merged_;
  const MhpOptions& options_;
  Best* best_;
  MhpStats* stats_;
  // Per-circle state (buffers reused across circles).
  int pole_a_ = -1;
  int pole_b_ = -1;
  WindowAggregate* up_ = nullptr;
  WindowAggregate* down_ = nullptr;
  const StopToken* stop_ = nullptr;
  std::vector<int> units_;       // on-circle unique indices
  std::vector<size_t> all_;      // 0 .. #units - 1
  std::vector<size_t> general_;  // positions of units with general duals
  std::vector<size_t> hemi_;     // positions of units whose dual is their own hemisphere
  std::vector<size_t> remaining_;
  std::vector<int8_t> orient_;
  std::vector<size_t> order_;    // all units in angular order
  std::vector<uint8_t> in_set_;  // membership of the set SeparableOf is called with
  std::vector<size_t> sorted_;
  std::vector<Vec3> prefix_;
  std::vector<uint8_t> flags_;
  std::vector<Separable> candidates_;
  std::vector<Separable> hemi_candidates_;
  std::vector<Separable> bound_candidates_;
  struct Scored {
    double bound;  // |t1| + |t2|
    Vec3 t1;
    Vec3 t2;
    size_t index;  // into the candidate list
  };
  std::vector<Scored> scored_;
  std::vector<Scored> bound_order_;
  std::array<SphericalPolygon, 2> root_;  // RootDual's cache
  std::array<bool, 2> root_ready_ = {false, false};
  std::vector<int> assigned_;  // per position: 0 side 1, 1 side 2, -1 not (yet) assigned
  std::vector<int> prefer_;    // per free unit: side tried first
  std::vector<double> gap_;    // per free unit: |a_u - b_u|
  bool budget_hit_ = false;    // max_branch_nodes reached during this circle's search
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
