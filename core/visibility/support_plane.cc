#include "core/visibility/support_plane.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>

#include "core/common/bounding_box.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/sampling/sphere_directions.h"

namespace sp::visibility_internal {
namespace {

constexpr int32_t kLeafSize = 8;
constexpr int32_t kExactSlabPoints = 4096;
// Subtrees of at least this many points poll the stop token (a few milliseconds of work each).
constexpr int32_t kPollPoints = 8192;
// Points per parallel range of the extreme-vertex pass.
constexpr size_t kExtremePoints = 16384;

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

// Solves the n x n system a x = b (row-major a, overwritten) by elimination with partial
// pivoting; false if a pivot is tiny against the largest diagonal entry (ill-conditioned).
template <int N>
bool SolveSmall(double (&a)[N][N], double (&b)[N], double (&x)[N]) {
  double diag = 0.0;
  for (int i = 0; i < N; ++i) diag = std::max(diag, std::fabs(a[i][i]));
  if (!(diag > 0.0)) return false;
  for (int col = 0; col < N; ++col) {
    int pivot = col;
    for (int row = col + 1; row < N; ++row) {
      if (std::fabs(a[row][col]) > std::fabs(a[pivot][col])) pivot = row;
    }
    if (!(std::fabs(a[pivot][col]) > 1e-10 * diag)) return false;
    std::swap(a[pivot], a[col]);
    std::swap(b[pivot], b[col]);
    for (int row = col + 1; row < N; ++row) {
      const double f = a[row][col] / a[col][col];
      for (int k = col; k < N; ++k) a[row][k] -= f * a[col][k];
      b[row] -= f * b[col];
    }
  }
  for (int row = N - 1; row >= 0; --row) {
    double sum = b[row];
    for (int k = row + 1; k < N; ++k) sum -= a[row][k] * x[k];
    x[row] = sum / a[row][row];
  }
  return true;
}

}  // namespace

VertexBoxTree::VertexBoxTree(const TriangleMesh& mesh, int64_t leaf_budget) : leaf_budget_(leaf_budget) {
  SP_CHECK(Init(mesh, StopToken{}).ok());  // a token nobody can stop
}

absl::StatusOr<std::unique_ptr<VertexBoxTree>> VertexBoxTree::Create(const TriangleMesh& mesh, const StopToken& stop,
                                                                     int64_t leaf_budget) {
  std::unique_ptr<VertexBoxTree> tree(new VertexBoxTree(leaf_budget));
  SP_RETURN_IF_ERROR(tree->Init(mesh, stop));
  return tree;
}

absl::Status VertexBoxTree::Init(const TriangleMesh& mesh, const StopToken& stop) {
  // The referenced vertices in vertex order, their box and scale: in parallel ranges of
  // vertices (counted, then copied to their place), exact minima and maxima merged in order.
  if (mesh.faces.empty()) return absl::OkStatus();
  const size_t vertex_count = mesh.vertices.size();
  std::unique_ptr<std::atomic<uint8_t>[]> referenced(new std::atomic<uint8_t>[vertex_count]);
  SP_RETURN_IF_ERROR(ParallelForChunks(vertex_count, kExtremePoints, stop, [&](size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) referenced[v].store(0, std::memory_order_relaxed);
  }));
  SP_RETURN_IF_ERROR(ParallelForChunks(mesh.faces.size(), kExtremePoints, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      for (int k = 0; k < 3; ++k) referenced[mesh.faces[f][k]].store(1, std::memory_order_relaxed);
    }
  }));
  struct Range {
    size_t first = 0, count = 0;
    Vec3 lo, hi;
    double scale = 0.0;
  };
  const Vec3 start = mesh.vertices[mesh.faces[0][0]];
  std::vector<Range> vertex_ranges((vertex_count + kExtremePoints - 1) / kExtremePoints,
                                   Range{0, 0, start, start, 0.0});
  auto range_end = [&](size_t r) { return std::min(vertex_count, (r + 1) * kExtremePoints); };
  SP_RETURN_IF_ERROR(ParallelForChunks(vertex_ranges.size(), 1, stop, [&](size_t first_range, size_t last_range) {
    for (size_t r = first_range; r < last_range; ++r) {
      Range& out = vertex_ranges[r];
      for (size_t v = r * kExtremePoints; v < range_end(r); ++v) {
        if (referenced[v].load(std::memory_order_relaxed) == 0) continue;
        ++out.count;
        const Vec3& x = mesh.vertices[v];
        for (int k = 0; k < 3; ++k) {
          out.lo[k] = std::min(out.lo[k], x[k]);
          out.hi[k] = std::max(out.hi[k], x[k]);
          out.scale = std::max(out.scale, std::fabs(x[k]));
        }
      }
    }
  }));
  size_t count = 0;
  Vec3 lo = start, hi = start;
  for (Range& r : vertex_ranges) {
    r.first = count;
    count += r.count;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], r.lo[k]);
      hi[k] = std::max(hi[k], r.hi[k]);
    }
    scale_ = std::max(scale_, r.scale);
  }
  if (count == 0) return absl::OkStatus();
  points_.resize(count);
  SP_RETURN_IF_ERROR(ParallelForChunks(vertex_ranges.size(), 1, stop, [&](size_t first_range, size_t last_range) {
    for (size_t r = first_range; r < last_range; ++r) {
      size_t i = vertex_ranges[r].first;
      for (size_t v = r * kExtremePoints; v < range_end(r); ++v) {
        if (referenced[v].load(std::memory_order_relaxed) != 0) points_[i++] = mesh.vertices[v];
      }
    }
  }));
  referenced.reset();
  nodes_.resize(static_cast<size_t>(NodeCount(static_cast<int64_t>(points_.size()))));
  std::atomic<bool> stopped{false};
  Build(0, 0, static_cast<int32_t>(points_.size()), lo, hi, stop, &stopped);
  if (stopped.load()) return stop.Check();
  // The six axis directions and a near-uniform set of the others. Each range of points keeps its
  // first extreme vertex per direction; ranges are merged in order with the same strict
  // comparison, so the first extreme vertex overall wins, as in one pass.
  std::vector<Vec3> directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& d : SphereDirections(kExtremeDirections - 6)) directions.push_back(d);
  const size_t ranges = (points_.size() + kExtremePoints - 1) / kExtremePoints;
  std::vector<double> best(ranges * directions.size(), -std::numeric_limits<double>::infinity());
  std::vector<int32_t> best_point(ranges * directions.size(), 0);
  SP_RETURN_IF_ERROR(ParallelForChunks(ranges, 1, stop, [&](size_t first_range, size_t last_range) {
    for (size_t r = first_range; r < last_range; ++r) {
      double* range_best = &best[r * directions.size()];
      int32_t* range_point = &best_point[r * directions.size()];
      const size_t end = std::min(points_.size(), (r + 1) * kExtremePoints);
      for (size_t i = r * kExtremePoints; i < end; ++i) {
        for (size_t k = 0; k < directions.size(); ++k) {
          const double h = Dot(points_[i], directions[k]);
          if (h > range_best[k]) {
            range_best[k] = h;
            range_point[k] = static_cast<int32_t>(i);
          }
        }
      }
    }
  }));
  extremes_.assign(directions.size(), points_[0]);
  for (size_t k = 0; k < directions.size(); ++k) {
    double overall = -std::numeric_limits<double>::infinity();
    for (size_t r = 0; r < ranges; ++r) {
      if (best[r * directions.size() + k] > overall) {
        overall = best[r * directions.size() + k];
        extremes_[k] = points_[best_point[r * directions.size() + k]];
      }
    }
  }
  return absl::OkStatus();
}

void VertexBoxTree::Build(int32_t index, int32_t begin, int32_t end, Vec3 lo, Vec3 hi, const StopToken& stop,
                          std::atomic<bool>* stopped) {
  if (end - begin >= kPollPoints) {
    if (stopped->load(std::memory_order_relaxed)) return;
    if (stop.StopRequested()) {
      stopped->store(true, std::memory_order_relaxed);
      return;
    }
  }
  Node& node = nodes_[index];
  const auto first = points_.begin() + begin, last = points_.begin() + end;
  // The exact slab about `axis` and the cap, given the node's exact box. The radius is the
  // square root of the largest squared distance from the axis: sqrt is monotonic and correctly
  // rounded, so that is the largest of the distances, bit for bit.
  auto exact_slab = [&](const Vec3& axis) {
    node.centre = (node.lo + node.hi) * 0.5;
    node.axis = axis;
    node.half_thickness = 0.0;
    double radius2 = 0.0;
    for (auto it = first; it != last; ++it) {
      const Vec3 offset = *it - node.centre;
      const double along = Dot(offset, node.axis);
      node.half_thickness = std::max(node.half_thickness, std::fabs(along));
      radius2 = std::max(radius2, SquaredNorm(offset - node.axis * along));
    }
    node.radius = std::sqrt(radius2);
    FitCap(node, begin, end);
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
    BoundingBox box;
    for (auto it = first; it != last; ++it) box.Add(*it);
    node.lo = box.min;
    node.hi = box.max;
    exact_slab(SquaredNorm(sum) > 0.0 ? Normalized(sum) : Vec3{0, 0, 1});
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
  auto build_left = [&] { Build(left, begin, mid, lo, left_hi, stop, stopped); };
  auto build_right = [&] { Build(right, mid, end, right_lo, hi, stop, stopped); };
  if (end - begin >= kPollPoints) {
    tbb::parallel_invoke(build_left, build_right);
  } else {
    build_left();
    build_right();
  }
  if (stopped->load(std::memory_order_relaxed)) return;  // the children may be unfilled
  const Node &a = nodes_[left], &b = nodes_[right];
  // The children's axes, sign-aligned and weighted by size (a slab bound ignores the sign).
  const Vec3 b_axis = Dot(a.axis, b.axis) >= 0.0 ? b.axis : -b.axis;
  const Vec3 axis_sum = a.axis * static_cast<double>(mid - begin) + b_axis * static_cast<double>(end - mid);
  const Vec3 node_axis = SquaredNorm(axis_sum) > 0.0 ? Normalized(axis_sum) : Vec3{0, 0, 1};
  // Nodes of up to kExactSlabPoints points (where tangent planes come close, so tightness pays):
  // exact bounds from their points. Larger ones: the union of the children's boxes, and a slab
  // that holds both children's slabs (valid, looser).
  // The box of an inner node's points is the union of its children's (minima and maxima are
  // exact, so it is the box of its points).
  BoundingBox box{a.lo, a.hi};
  box.Add(BoundingBox{b.lo, b.hi});
  node.lo = box.min;
  node.hi = box.max;
  if (end - begin <= kExactSlabPoints) {
    exact_slab(node_axis);
    return;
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
    node.half_thickness =
        std::max(node.half_thickness, std::fabs(along) + child->half_thickness * cos_tilt + child->radius * sin_tilt);
    node.radius =
        std::max(node.radius, Norm(offset - node.axis * along) + child->half_thickness * sin_tilt + child->radius);
  }
}

int64_t VertexBoxTree::capped_node_count() const {
  return std::count_if(nodes_.begin(), nodes_.end(), [](const Node& node) { return node.cap_extent >= 0.0; });
}

void VertexBoxTree::FitCap(Node& node, int32_t begin, int32_t end) const {
  node.cap_extent = -1.0;
  if (end - begin < 6 || !(node.radius > 0.0)) return;
  const Vec3& a = node.axis;
  const Vec3 pick = std::fabs(a.x) <= std::fabs(a.y) && std::fabs(a.x) <= std::fabs(a.z)
                        ? Vec3{1, 0, 0}
                        : (std::fabs(a.y) <= std::fabs(a.z) ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  node.e1 = Normalized(Cross(a, pick));
  node.e2 = Cross(a, node.e1);
  // Least squares for Z = c0 + B . W - W^T K' W in coordinates scaled by 1/radius (for the
  // conditioning of the normal equations); then b = B and K = K' / radius.
  const double s = 1.0 / node.radius;
  double m[6][6] = {}, rhs[6] = {};
  for (int32_t i = begin; i < end; ++i) {
    const Vec3 o = points_[i] - node.centre;
    const double x = Dot(o, node.e1) * s, y = Dot(o, node.e2) * s, z = Dot(o, a) * s;
    const double phi[6] = {1.0, x, y, -x * x, -2.0 * x * y, -y * y};
    for (int r = 0; r < 6; ++r) {
      rhs[r] += phi[r] * z;
      for (int c = r; c < 6; ++c) m[r][c] += phi[r] * phi[c];
    }
  }
  for (int r = 1; r < 6; ++r) {
    for (int c = 0; c < r; ++c) m[r][c] = m[c][r];
  }
  double theta[6];
  if (!SolveSmall(m, rhs, theta)) return;
  // K made positive definite and well conditioned: its eigenvalues clamped to [1e-6, 1] /
  // radius. Any positive definite K gives a valid cap, since cap_top and cap_extent are then
  // taken from the points themselves; a curvature above 1 / radius is no gentle patch anyway.
  const double kxx = theta[3] * s, kxy = theta[4] * s, kyy = theta[5] * s;
  const double angle = 0.5 * std::atan2(2.0 * kxy, kxx - kyy);
  const double c = std::cos(angle), t = std::sin(angle);
  const double floor = 1e-6 * s;
  const double l1 = std::clamp(kxx * c * c + 2.0 * kxy * c * t + kyy * t * t, floor, s);
  const double l2 = std::clamp(kxx * t * t - 2.0 * kxy * c * t + kyy * c * c, floor, s);
  const double k[3] = {l1 * c * c + l2 * t * t, (l1 - l2) * c * t, l1 * t * t + l2 * c * c};
  const double b[2] = {theta[1], theta[2]};
  if (!(std::fabs(b[0]) + std::fabs(b[1]) <= 1.0)) return;  // axis far from the patch normal
  double top = -std::numeric_limits<double>::infinity(), extent = 0.0;
  for (int32_t i = begin; i < end; ++i) {
    const Vec3 o = points_[i] - node.centre;
    const double x = Dot(o, node.e1), y = Dot(o, node.e2), z = Dot(o, a);
    const double q = k[0] * x * x + 2.0 * k[1] * x * y + k[2] * y * y;
    top = std::max(top, z - b[0] * x - b[1] * y + q);
    extent = std::max(extent, q);
  }
  // A cap whose sag exceeds the node's size is no gentle patch; its terms would also be large
  // against the round-off margins of AllBelow().
  if (!(extent <= node.radius) || !(std::fabs(top) <= 2.0 * node.radius)) return;
  // K^-1 from the same eigenvectors and eigenvalues.
  node.cap_kinv[0] = c * c / l1 + t * t / l2;
  node.cap_kinv[1] = (1.0 / l1 - 1.0 / l2) * c * t;
  node.cap_kinv[2] = t * t / l1 + c * c / l2;
  node.cap_b[0] = b[0];
  node.cap_b[1] = b[1];
  node.cap_top = top;
  node.cap_extent = extent;
}

double VertexBoxTree::NodeHeight(const Node& node, const Vec3& p, const Vec3& n, double limit) const {
  const double box = BoxHeight(node.lo, node.hi, p, n);
  if (box <= limit) return box;  // the cheaper bound already decides
  const double along = Dot(node.axis, n);
  // |n| need not be 1: the part of n across the axis has length sqrt(|n|^2 - along^2).
  const double across = std::sqrt(std::max(0.0, SquaredNorm(n) - along * along));
  const double base = Dot(node.centre - p, n);
  const double slab = base + node.half_thickness * std::fabs(along) + node.radius * across;
  if (slab <= limit || node.cap_extent < 0.0 || !(along > 0.0)) return std::min(box, slab);
  // n = along * axis + g (g across): over the cap, (v - centre) . n <= along * (cap_top +
  // q . w - w^T K w) with q = g / along + b, whose largest value over w^T K w <= extent is
  // |u|^2 / 4 for |u| = sqrt(q^T K^-1 q) <= 2 sqrt(extent), else |u| sqrt(extent) - extent.
  const double q0 = Dot(node.e1, n) / along + node.cap_b[0];
  const double q1 = Dot(node.e2, n) / along + node.cap_b[1];
  // Raised by 1e-6 relative: K and K^-1 are rounded separately, and with eigenvalues up to 1e6
  // apart their product differs from the identity by up to about 1e-10 along the flat axis.
  const double u2 =
      (node.cap_kinv[0] * q0 * q0 + 2.0 * node.cap_kinv[1] * q0 * q1 + node.cap_kinv[2] * q1 * q1) * (1.0 + 1e-6);
  const double u = std::sqrt(std::max(0.0, u2)), root = std::sqrt(node.cap_extent);
  const double rise = u <= 2.0 * root ? 0.25 * u2 : u * root - node.cap_extent;
  const double cap = base + along * (node.cap_top + rise);
  return std::min({box, slab, cap});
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
