#include "core/visibility/support_plane.h"

#include <algorithm>
#include <cmath>

namespace sp::visibility_internal {
namespace {

constexpr int32_t kLeafSize = 8;

// Largest value of (x - p) . n over the box [lo, hi].
double BoxHeight(const Vec3& lo, const Vec3& hi, const Vec3& p, const Vec3& n) {
  double h = 0.0;
  for (int i = 0; i < 3; ++i) h += n[i] * ((n[i] >= 0.0 ? hi[i] : lo[i]) - p[i]);
  return h;
}

}  // namespace

VertexBoxTree::VertexBoxTree(const TriangleMesh& mesh) {
  std::vector<char> referenced(mesh.vertices.size(), 0);
  for (const Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) referenced[f[k]] = 1;
  }
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!referenced[v]) continue;
    points_.push_back(mesh.vertices[v]);
    for (int i = 0; i < 3; ++i) scale_ = std::max(scale_, std::fabs(mesh.vertices[v][i]));
  }
  if (!points_.empty()) {
    nodes_.reserve(2 * points_.size() / kLeafSize + 2);
    Build(0, static_cast<int32_t>(points_.size()));
  }
}

int32_t VertexBoxTree::Build(int32_t begin, int32_t end) {
  const int32_t index = static_cast<int32_t>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = points_[begin], hi = points_[begin];
  for (int32_t i = begin + 1; i < end; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], points_[i][k]);
      hi[k] = std::max(hi[k], points_[i][k]);
    }
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (end - begin <= kLeafSize) {
    nodes_[index].begin = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  // Median split on the longest axis: balanced, so the depth stays below 64 for any size that
  // fits an int32_t.
  const Vec3 size = hi - lo;
  const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
  const int32_t mid = begin + (end - begin) / 2;
  std::nth_element(points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
                   [axis](const Vec3& a, const Vec3& b) { return a[axis] < b[axis]; });
  Build(begin, mid);
  const int32_t right = Build(mid, end);
  nodes_[index].right = right;
  return index;
}

bool VertexBoxTree::AllBelow(const Vec3& p, const Vec3& n, double tau) const {
  if (!IsFinite(p) || !IsFinite(n) || !std::isfinite(tau)) return false;
  if (nodes_.empty()) return true;
  const double scale = std::max({scale_, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  const double limit = tau - 1e-12 * scale;
  // A box is skipped only if its corner height is below the limit by more than the round-off
  // difference between a corner's computed height and a vertex's (a few ulps of 2 * scale).
  const double box_limit = limit - 1e-14 * scale;
  if (!(BoxHeight(nodes_[0].lo, nodes_[0].hi, p, n) > box_limit)) return true;
  // Depth-first, higher box first: a vertex above the plane, if any, is usually found at once.
  int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (int32_t i = node.begin; i < node.begin + node.count; ++i) {
        if (!(Dot(points_[i] - p, n) <= limit)) return false;
      }
      continue;
    }
    const int32_t first = static_cast<int32_t>(&node - nodes_.data()) + 1, second = node.right;
    const double h1 = BoxHeight(nodes_[first].lo, nodes_[first].hi, p, n);
    const double h2 = BoxHeight(nodes_[second].lo, nodes_[second].hi, p, n);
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
