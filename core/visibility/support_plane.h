// Private to core/visibility (no Embree here; its tests and benchmark use it directly): decides
// whether the whole part lies below a plane, which settles a sample's accessibility without
// casting a ray.
//
// Why: if every vertex of the mesh is at most tau above the plane through p with normal n, so is
// every point of every triangle (a linear function on a triangle peaks at a vertex). A tool
// whose ball centre starts at height h = centre_offset above that plane and moves along d with
// d . n >= 0 stays at height >= h, hence farther than h - tau from every triangle. With
// tau < h - r_s the swept ball keeps its clearance r_s: the sample is accessible from its whole
// hemisphere, and its start is clear. Faces on the part's convex hull (the top, the outer walls
// of a CAM part, the outer half of a torus) pass this test; pockets, slots and undercuts do not.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_SUPPORT_PLANE_H_
#define SETUP_PLANNER_CORE_VISIBILITY_SUPPORT_PLANE_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"

namespace sp::visibility_internal {

// A bounding-box hierarchy over the vertices that the faces reference (unreferenced vertices are
// not part of the surface), and the extreme vertex in each of kExtremeDirections fixed
// directions. Immutable after construction; queries are thread-safe.
class VertexBoxTree {
 public:
  // A query that would open more than `leaf_budget` leaves answers false ("not shown"): the
  // caller then casts its rays, so the answer of the oracle is the same either way, and the
  // cost of a query stays bounded on parts with a long, nearly flat support (a large dome).
  explicit VertexBoxTree(const TriangleMesh& mesh, int64_t leaf_budget = kDefaultLeafBudget);
  static constexpr int64_t kDefaultLeafBudget = 256;
  // The same, polling `stop` while it builds (subtrees are built in parallel with oneTBB; the
  // tree does not depend on scheduling). Errors: Cancelled / DeadlineExceeded from `stop`.
  static absl::StatusOr<std::unique_ptr<VertexBoxTree>> Create(const TriangleMesh& mesh, const StopToken& stop,
                                                               int64_t leaf_budget = kDefaultLeafBudget);

  // True if every referenced vertex v has (v - p) . n <= tau as computed in double, with a
  // margin of 1e-12 times the coordinate scale subtracted from tau so that round-off in the dot
  // products can only make the answer "no", and this is shown within the leaf budget. An empty
  // mesh gives true.
  bool AllBelow(const Vec3& p, const Vec3& n, double tau) const;

  int64_t point_count() const { return static_cast<int64_t>(points_.size()); }
  // Nodes that carry a cap (for tests: the curved-surface comparisons must exercise them).
  int64_t capped_node_count() const;

 private:
  // Two bounds on the vertices of a node: the box [lo, hi], and a slab about `centre` of
  // half-thickness `half_thickness` along the unit `axis` (the patch's normal) and radius
  // `radius` across it. A tangent plane is nearly parallel to the surface patches it touches,
  // where the slab is far tighter than the box's corner.
  //
  // Nodes of up to a few thousand points also carry a cap: in the frame (axis, e1, e2) about
  // `centre`, with w the offset across the axis and z the height along it, every point has
  // z <= cap_top + b . w - w^T K w and w^T K w <= cap_extent for a positive definite K fitted to
  // the patch (cap_kinv holds K^-1). A tangent plane tilted against a curved patch passes above
  // its rim by about the patch's sag, which the slab counts as thickness and the cap does not.
  struct Node {
    Vec3 lo, hi;
    Vec3 centre, axis;
    double half_thickness = 0.0, radius = 0.0;
    Vec3 e1, e2;
    double cap_top = 0.0, cap_extent = -1.0;  // cap_extent < 0: no cap
    double cap_b[2] = {0.0, 0.0};
    double cap_kinv[3] = {0.0, 0.0, 0.0};  // K^-1 as (xx, xy, yy)
    int32_t begin = 0;                     // leaves: first point; inner nodes: unused
    int32_t count = 0;                     // leaves: number of points; inner nodes: 0
    int32_t right = 0;                     // inner nodes: index of the second child (the first is this + 1)
  };
  VertexBoxTree(int64_t leaf_budget) : leaf_budget_(leaf_budget) {}
  absl::Status Init(const TriangleMesh& mesh, const StopToken& stop);
  // Fills nodes_[index] and its subtree over points_[begin, end), which lie in [lo, hi]. Once
  // `stop` fires (polled at the nodes of kPollPoints or more points) it returns early and sets
  // `*stopped`; the tree is then unusable.
  void Build(int32_t index, int32_t begin, int32_t end, Vec3 lo, Vec3 hi, const StopToken& stop,
             std::atomic<bool>* stopped);
  // An upper bound on (v - p) . n over the node's vertices (the box's alone once it is <= limit,
  // the slab's once that is).
  double NodeHeight(const Node& node, const Vec3& p, const Vec3& n, double limit) const;
  // Fits and stores the cap of `node` over points_[begin, end) (leaves it off when the fit is
  // ill-conditioned or the patch is not a gentle one).
  void FitCap(Node& node, int32_t begin, int32_t end) const;

  // The vertex farthest along each of a fixed set of directions: a plane that misses the part
  // usually has one of them above it (the top face over a pocket floor, the far side of a torus
  // over its inner equator), which answers "no" in a few dot products before the tree walk.
  static constexpr int kExtremeDirections = 70;
  std::vector<Vec3> extremes_;

  std::vector<Vec3> points_;  // reordered so that every leaf holds a contiguous range
  std::vector<Node> nodes_;
  double scale_ = 0.0;  // largest absolute coordinate
  int64_t leaf_budget_;
};

}  // namespace sp::visibility_internal

#endif  // SETUP_PLANNER_CORE_VISIBILITY_SUPPORT_PLANE_H_
