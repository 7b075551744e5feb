#include "core/visibility/support_plane.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_invoke.h>

#include "core/sampling/sphere_directions.h"

namespace sp::visibility_internal {
namespace {

constexpr int32_t kLeafSize = 8;
constexpr int32_t kExactSlabPoints = 4096;

// Nodes of the subtree over `count` points (median splits down to leaves of kLeafSize): the
// layout is fixed in advance, so both halves can be built in parallel into their own slots.
int64_t NodeCount(int64_t count) {
  if (count <= kLeafSize) return 1;
  return 1 + NodeCount(count / 2) + NodeCount(count - count / 2);
}

// Largest value of (x - p) . n over the box [lo, hi].
double BoxHeight(const Vec3& lo, const Vec3& hi, const Vec3& p, const Vec3& n) {
  double h = 0.0;
  for (int i = 0; i < 3; ++i) h += n[i] * ((n[i] >= 0.0 ? hi[i] : lo[i]) - p[i]);
  return h;
}

}  // namespace

VertexBoxTree::VertexBoxTree(const TriangleMesh& mesh, int64_t leaf_budget)
    : leaf_budget_(leaf_budget) {
  std::vector<char> referenced(mesh.vertices.size(), 0);
  for (const Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) referenced[f[k]] = 1;
  }
  size_t count = 0;
  for (char r : referenced) count += r != 0;
  if (count == 0) return;
  points_.reserve(count);
  Vec3 lo = mesh.vertices[mesh.faces[0][0]], hi = lo;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!referenced[v]) continue;
    const Vec3& x = mesh.vertices[v];
    points_.push_back(x);
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
      scale_ = std::max(scale_, std::fabs(x[k]));
    }
  }
  nodes_.resize(static_cast<size_t>(NodeCount(static_cast<int64_t>(points_.size()))));
  Build(0, 0, static_cast<int32_t>(points_.size()), lo, hi);
  // The six axis directions and a near-uniform set of the others, in one pass over the points.
  std::vector<Vec3> directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& d : SphereDirections(kExtremeDirections - 6)) directions.push_back(d);
  std::vector<double> best(directions.size(), -std::numeric_limits<double>::infinity());
  extremes_.assign(directions.size(), points_[0]);
  for (const Vec3& v : points_) {
    for (size_t k = 0; k < directions.size(); ++k) {
      const double h = Dot(v, directions[k]);
      if (h > best[k]) {
        best[k] = h;
        extremes_[k] = v;
      }
    }
  }
}

void VertexBoxTree::Build(int32_t index, int32_t begin, int32_t end, Vec3 lo, Vec3 hi) {
  Node& node = nodes_[index];
  const auto first = points_.begin() + begin, last = points_.begin() + end;
  // Exact box, and the exact slab about `axis`.
  auto exact_bounds = [&](const Vec3& axis) {
    node.lo = node.hi = *first;
    for (auto it = first; it != last; ++it) {
      for (int k = 0; k < 3; ++k) {
        node.lo[k] = std::min(node.lo[k], (*it)[k]);
        node.hi[k] = std::max(node.hi[k], (*it)[k]);
      }
    }
    node.centre = (node.lo + node.hi) * 0.5;
    node.axis = axis;
    node.half_thickness = node.radius = 0.0;
    for (auto it = first; it != last; ++it) {
      const Vec3 offset = *it - node.centre;
      const double along = Dot(offset, node.axis);
      node.half_thickness = std::max(node.half_thickness, std::fabs(along));
      node.radius = std::max(node.radius, Norm(offset - node.axis * along));
    }
  };
  if (end - begin <= kLeafSize) {
    // The patch's normal, estimated as the sum of the fan of cross products about the first
    // point, each turned to agree with the running sum (the point order is arbitrary). Any
    // unit axis gives valid bounds; a good one gives tight ones.
    Vec3 sum;
    for (auto it = first + 1; it + 1 < last; ++it) {
      for (auto jt = it + 1; jt < last; ++jt) {
        const Vec3 c = Cross(*it - *first, *jt - *first);
        sum += Dot(c, sum) >= 0.0 ? c : -c;
      }
    }
    exact_bounds(SquaredNorm(sum) > 0.0 ? Normalized(sum) : Vec3{0, 0, 1});
    node.begin = begin;
    node.count = end - begin;
    return;
  }
  // Median split on the longest axis of [lo, hi] (a box that holds the points: the parent's,
  // cut at its median), balanced, so the depth stays below 64 for any int32_t size.
  const Vec3 size = hi - lo;
  const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
  const int32_t mid = begin + (end - begin) / 2;
  std::nth_element(first, points_.begin() + mid, last,
                   [axis](const Vec3& a, const Vec3& b) { return a[axis] < b[axis]; });
  const double cut = points_[mid][axis];
  Vec3 left_hi = hi, right_lo = lo;
  left_hi[axis] = cut;
  right_lo[axis] = cut;
  const int32_t left = index + 1;
  const int32_t right = left + static_cast<int32_t>(NodeCount(mid - begin));
  node.right = right;
  auto build_left = [&] { Build(left, begin, mid, lo, left_hi); };
  auto build_right = [&] { Build(right, mid, end, right_lo, hi); };
  if (end - begin >= (1 << 16)) {
    tbb::parallel_invoke(build_left, build_right);
  } else {
    build_left();
    build_right();
  }
  const Node &a = nodes_[left], &b = nodes_[right];
  // The children's axes, sign-aligned and weighted by size (a slab bound ignores the sign).
  const Vec3 b_axis = Dot(a.axis, b.axis) >= 0.0 ? b.axis : -b.axis;
  const Vec3 axis_sum = a.axis * static_cast<double>(mid - begin) + b_axis * static_cast<double>(end - mid);
  const Vec3 node_axis = SquaredNorm(axis_sum) > 0.0 ? Normalized(axis_sum) : Vec3{0, 0, 1};
  // Nodes of up to kExactSlabPoints points (where tangent planes come close, so tightness pays):
  // exact bounds from their points. Larger ones: the union of the children's boxes, and a slab
  // that holds both children's slabs (valid, looser).
  if (end - begin <= kExactSlabPoints) {
    exact_bounds(node_axis);
    return;
  }
  for (int k = 0; k < 3; ++k) {
    node.lo[k] = std::min(a.lo[k], b.lo[k]);
    node.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
  node.centre = (node.lo + node.hi) * 0.5;
  node.axis = node_axis;
  for (const Node* child : {&a, &b}) {
    const Vec3 offset = child->centre - node.centre;
    const double along = Dot(offset, node.axis);
    const double cos_tilt = std::min(1.0, std::fabs(Dot(child->axis, node.axis)));
    const double sin_tilt = std::sqrt(std::max(0.0, 1.0 - cos_tilt * cos_tilt));
    // A point of the child is offset + a u + w (|a| <= t, |w| <= R, w across u): along the
    // parent's axis at most |along| + t cos + R sin, across it at most |offset across| + t sin + R.
    node.half_thickness = std::max(node.half_thickness, std::fabs(along) +
                                                            child->half_thickness * cos_tilt +
                                                            child->radius * sin_tilt);
    node.radius = std::max(node.radius, Norm(offset - node.axis * along) +
                                            child->half_thickness * sin_tilt + child->radius);
  }
}

double VertexBoxTree::NodeHeight(const Node& node, const Vec3& p, const Vec3& n,
                                 double limit) const {
  const double box = BoxHeight(node.lo, node.hi, p, n);
  if (box <= limit) return box;  // the cheaper bound already decides
  const double along = Dot(node.axis, n);
  // |n| need not be 1: the part of n across the axis has length sqrt(|n|^2 - along^2).
  const double across = std::sqrt(std::max(0.0, SquaredNorm(n) - along * along));
  const double slab =
      Dot(node.centre - p, n) + node.half_thickness * std::fabs(along) + node.radius * across;
  return std::min(box, slab);
}

bool VertexBoxTree::AllBelow(const Vec3& p, const Vec3& n, double tau) const {
  if (!IsFinite(p) || !IsFinite(n) || !std::isfinite(tau)) return false;
  if (nodes_.empty()) return true;

  const double scale = std::max({scale_, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  const double limit = tau - 1e-12 * scale;
  // A node is skipped only if its bound is below the limit by more than the round-off of the
  // bound and of a vertex's computed height (tens of ulps of the coordinate scale; the slab's
  // half-thickness and radius are rounded up by their own computation only to the same order).
  const double box_limit = limit - 1e-13 * scale;
  for (const Vec3& v : extremes_) {
    if (!(Dot(v - p, n) <= limit)) return false;
  }
  if (!(NodeHeight(nodes_[0], p, n, box_limit) > box_limit)) return true;
  // Depth-first, higher box first: a vertex above the plane, if any, is usually found at once.
  int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  int64_t leaves = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      if (++leaves > leaf_budget_) return false;  // not shown within the budget
      for (int32_t i = node.begin; i < node.begin + node.count; ++i) {
        if (!(Dot(points_[i] - p, n) <= limit)) return false;
      }
      continue;
    }
    const int32_t first = static_cast<int32_t>(&node - nodes_.data()) + 1, second = node.right;
    const double h1 = NodeHeight(nodes_[first], p, n, box_limit);
    const double h2 = NodeHeight(nodes_[second], p, n, box_limit);
    const bool open1 = !(h1 <= box_limit), open2 = !(h2 <= box_limit);
    if (open1 && open2) {
      stack[top++] = h1 >= h2 ? second : first;
      stack[top++] = h1 >= h2 ? first : second;
    } else if (open1) {
      stack[top++] = first;
    } else if (open2) {
      stack[top++] = second;
    }
  }
  return true;
}

}  // namespace sp::visibility_internal
