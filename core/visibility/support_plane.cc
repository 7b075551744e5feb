#include "core/visibility/support_plane.h"

#include <algorithm>
#include <cmath>

#include "core/sampling/sphere_directions.h"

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

VertexBoxTree::VertexBoxTree(const TriangleMesh& mesh, int64_t leaf_budget)
    : leaf_budget_(leaf_budget) {
  // Area-weighted vertex normals; zero marks an unreferenced vertex (a referenced one with a
  // zero sum still gets a valid, only looser, slab).
  std::vector<Vec3> vertex_normals(mesh.vertices.size());
  std::vector<char> referenced(mesh.vertices.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Vec3 scaled = FaceNormalScaled(mesh, static_cast<int32_t>(f));
    for (int k = 0; k < 3; ++k) {
      referenced[mesh.faces[f][k]] = 1;
      vertex_normals[mesh.faces[f][k]] += scaled;
    }
  }
  std::vector<Vec3> normals;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!referenced[v]) continue;
    points_.push_back(mesh.vertices[v]);
    normals.push_back(Normalized(vertex_normals[v]));
    for (int i = 0; i < 3; ++i) scale_ = std::max(scale_, std::fabs(mesh.vertices[v][i]));
  }
  if (points_.empty()) return;
  nodes_.reserve(2 * points_.size() / kLeafSize + 2);
  Build(0, static_cast<int32_t>(points_.size()), &normals);
  // The six axis directions and a near-uniform set of the others.
  std::vector<Vec3> directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& d : SphereDirections(kExtremeDirections - 6)) directions.push_back(d);
  for (const Vec3& d : directions) {
    const Vec3* best = &points_[0];
    for (const Vec3& v : points_) {
      if (Dot(v, d) > Dot(*best, d)) best = &v;
    }
    extremes_.push_back(*best);
  }
}

int32_t VertexBoxTree::Build(int32_t begin, int32_t end, std::vector<Vec3>* normals) {
  const int32_t index = static_cast<int32_t>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = points_[begin], hi = points_[begin], normal_sum;
  for (int32_t i = begin; i < end; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], points_[i][k]);
      hi[k] = std::max(hi[k], points_[i][k]);
    }
    normal_sum += (*normals)[i];
  }
  Node& node = nodes_[index];
  node.lo = lo;
  node.hi = hi;
  node.centre = (lo + hi) * 0.5;
  node.axis = SquaredNorm(normal_sum) > 0.0 ? Normalized(normal_sum) : Vec3{0, 0, 1};
  for (int32_t i = begin; i < end; ++i) {
    const Vec3 offset = points_[i] - node.centre;
    const double along = Dot(offset, node.axis);
    node.half_thickness = std::max(node.half_thickness, std::fabs(along));
    node.radius = std::max(node.radius, Norm(offset - node.axis * along));
  }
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
  std::vector<int32_t> order(end - begin);
  for (int32_t i = begin; i < end; ++i) order[i - begin] = i;
  std::nth_element(order.begin(), order.begin() + (mid - begin), order.end(),
                   [&](int32_t a, int32_t b) { return points_[a][axis] < points_[b][axis]; });
  std::vector<Vec3> points(order.size()), moved_normals(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    points[i] = points_[order[i]];
    moved_normals[i] = (*normals)[order[i]];
  }
  std::copy(points.begin(), points.end(), points_.begin() + begin);
  std::copy(moved_normals.begin(), moved_normals.end(), normals->begin() + begin);
  Build(begin, mid, normals);
  const int32_t right = Build(mid, end, normals);
  nodes_[index].right = right;
  return index;
}

double VertexBoxTree::NodeHeight(const Node& node, const Vec3& p, const Vec3& n,
                                 double limit) const {
  const double box = BoxHeight(node.lo, node.hi, p, n);
  if (box <= limit) return box;  // the cheaper bound already decides
  const double along = Dot(node.axis, n);
  const double across = std::sqrt(std::max(0.0, 1.0 - along * along));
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
