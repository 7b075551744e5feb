#include "core/mhp/on_circle_search.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <utility>

#include "core/common/margins.h"
#include "core/common/status_macros.h"

namespace sp::mhp_internal {

double Support(const SphericalPolygon& c, const Vec3& x) {
  if (x.x == 0.0 && x.y == 0.0 && x.z == 0.0) return 0.0;
  const std::optional<Vec3> n = c.ClosestPoint(x);
  SP_CHECK(n.has_value());
  return Dot(*n, x);
}

absl::Status OnCircleSearch::Run(const OnCircle& circle, std::array<SphericalPolygon, 2> root, const Vec3& up_sum,
                                 const Vec3& down_sum, const std::vector<Separable>& hemi_candidates,
                                 const StopToken& stop, const SplitKey& at, bool* truncated) {
  circle_ = &circle;
  hemi_candidates_ = &hemi_candidates;
  stop_ = &stop;
  assigned_.assign(circle.units.size(), -1);
  Node root_node;
  root_node.c = std::move(root);
  root_node.t = {up_sum, down_sum};
  root_node.free = circle.general;
  budget_hit_ = false;
  next_key_ = at;
  SP_RETURN_IF_ERROR(Search(std::move(root_node)));
  *truncated = budget_hit_;
  return absl::OkStatus();
}

// assigned_ is not undone on backtracking: on every root-to-leaf path each general unit is
// assigned exactly once before the leaf reads it.
absl::Status OnCircleSearch::Search(Node node) {
  if (stats_->branch_nodes >= options_.max_branch_nodes) {
    budget_hit_ = true;
    return absl::OkStatus();
  }
  ++stats_->branch_nodes;
  if ((stats_->branch_nodes & 1023) == 0) SP_RETURN_IF_ERROR(stop_->Check());
  // The cheapest bound first: most nodes of a circle that cannot win die here.
  // Leaves are evaluated in depth-first order, so every leaf below comes at or after next_key_.
  if (best_->Dominates(ZonotopeBound(node), next_key_)) {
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
  const OnCircle& circle = *circle_;
  double bound = Support(node.c[0], node.t[0]) + Support(node.c[1], node.t[1]);
  double scale = Norm(node.t[0]) + Norm(node.t[1]);
  prefer_.clear();
  gap_.clear();
  for (size_t q = 0; q < node.free.size(); ++q) {
    const size_t p = node.free[q];
    const double a = Support(node.inter[q][0], W(p));
    const double b = Support(node.inter[q][1], W(p));
    bound += std::max(a, b);
    scale += merged_.weight[circle.units[p]];
    prefer_.push_back(a >= b ? 0 : 1);
    gap_.push_back(std::fabs(a - b));
  }
  for (size_t h = 0; h < circle.hemi.size(); ++h) {
    const size_t p = circle.hemi[h];
    double term = -std::numeric_limits<double>::infinity();
    for (int s = 0; s < 2; ++s) {
      if (node.hemi_fits[h][s]) term = std::max(term, Support(node.c[s], W(p)));
    }
    bound += term;
    scale += merged_.weight[circle.units[p]];
  }
  // Rounded support values are at most a few ulps of `scale` below the true ones.
  const double slack = 1e-12 * scale;
  if (best_->Dominates(bound + slack, next_key_)) {
    ++stats_->pruned;
    return absl::OkStatus();
  }
  if ((best_->feasible || best_->shared != nullptr) && !SupportZonotopeBoundBeatsBest(node, slack)) {
    ++stats_->pruned;
    return absl::OkStatus();
  }
  if (node.free.empty()) {
    const auto& c = node.c;
    evaluator_->Evaluate(
        circle, [&c](int side) -> const SphericalPolygon& { return c[side]; }, node.t[0], node.t[1], circle.hemi,
        *hemi_candidates_, /*sorted=*/false, assigned_, next_key_);
    next_key_.rank += static_cast<int64_t>(hemi_candidates_->size());
    return absl::OkStatus();
  }
  // Branch on the unit whose support terms differ most between the sides (weight breaks
  // ties): its other side is the likelier to be cut at once, and committing it shrinks a side
  // intersection, which tightens every bound below. The preferred side goes first, so good
  // incumbents come early.
  size_t pick = 0;
  for (size_t q = 1; q < node.free.size(); ++q) {
    const double gap_q = gap_[q], gap_pick = gap_[pick];
    const double w_q = merged_.weight[circle.units[node.free[q]]];
    const double w_pick = merged_.weight[circle.units[node.free[pick]]];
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
void OnCircleSearch::Assign(Node* node, size_t q, int side, SphericalPolygon side_dual) {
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
bool OnCircleSearch::Propagate(Node* node) {
  const OnCircle& circle = *circle_;
  node->inter.resize(node->free.size());
  node->hemi_fits.resize(circle.hemi.size());
  while (!node->fresh[0] || !node->fresh[1]) {
    const std::array<bool, 2> redo = {!node->fresh[0], !node->fresh[1]};
    node->fresh = {true, true};  // Assign clears a side it changes: another pass
    for (size_t q = 0; q < node->free.size();) {
      const SphericalPolygon& dual = merged_.duals[circle.units[node->free[q]]];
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
    for (size_t h = 0; h < circle.hemi.size(); ++h) {
      const Vec3& n = merged_.dirs[circle.units[circle.hemi[h]]];
      for (int s = 0; s < 2; ++s) {
        if (redo[s]) node->hemi_fits[h][s] = !node->c[s].Clip(n).IsEmpty();
      }
      if (!node->hemi_fits[h][0] && !node->hemi_fits[h][1]) return false;
    }
  }
  return true;
}

// The node's unassigned units: the free general ones and every hemisphere-dual one.
void OnCircleSearch::SetRemaining(const Node& node) {
  remaining_ = node.free;
  remaining_.insert(remaining_.end(), circle_->hemi.begin(), circle_->hemi.end());
}

// Upper bound on E over every completion of a node: the unassigned units R add s_S to side 1
// and s_R - s_S to side 2, and E <= |t1 + s_S| + |t2 + s_R - s_S|, a convex function of s_S.
// Its maximum over all subsets S is attained at a vertex of the zonotope of R, i.e. at a
// separable S. A small relative margin absorbs the rounding of the norms.
double OnCircleSearch::ZonotopeBound(const Node& node) {
  SetRemaining(node);
  Vec3 total;
  separable_.Enumerate(circle_->order, circle_->weighted, remaining_, &bound_candidates_, &total);
  double bound = 0.0;
  for (const Separable& c : bound_candidates_) {
    bound = std::max(bound, Norm(node.t[0] + c.s1) + Norm(node.t[1] + total - c.s1));
  }
  return PaddedBound(bound);
}

// The same argument with h_c1, h_c2 in place of the norms (support functions are convex
// too): E <= max over separable S of h_c1(t1 + s_S) + h_c2(t2 + s_R - s_S). Only decides
// whether that beats the best E: candidates in decreasing |.| + |.| (an upper bound of each
// term), stopping at the first that beats it or once |.| + |.| no longer can.
bool OnCircleSearch::SupportZonotopeBoundBeatsBest(const Node& node, double slack) {
  SetRemaining(node);
  Vec3 total;
  separable_.Enumerate(circle_->order, circle_->weighted, remaining_, &bound_candidates_, &total);
  bound_order_.clear();
  for (size_t c = 0; c < bound_candidates_.size(); ++c) {
    const Vec3& s1 = bound_candidates_[c].s1;
    bound_order_.push_back({Norm(node.t[0] + s1) + Norm(node.t[1] + total - s1), Vec3{}, Vec3{}, c});
  }
  std::sort(bound_order_.begin(), bound_order_.end(),
            [](const CandidateEvaluator::Scored& x, const CandidateEvaluator::Scored& y) {
              return x.bound != y.bound ? x.bound > y.bound : x.index < y.index;
            });
  for (const CandidateEvaluator::Scored& o : bound_order_) {
    if (best_->Dominates(PaddedBound(o.bound) + slack, next_key_)) return false;
    const Vec3& s1 = bound_candidates_[o.index].s1;
    const double h = Support(node.c[0], node.t[0] + s1) + Support(node.c[1], node.t[1] + total - s1);
    if (!best_->Dominates(h + slack, next_key_)) return true;
  }
  return false;
}

}  // namespace sp::mhp_internal
