// Private to core/visibility (no Embree here; tests use it directly): decides whether the whole
// part lies below a plane, which settles a sample's accessibility without casting a ray.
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

#include <cstdint>
#include <vector>

#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"

namespace sp::visibility_internal {

// A bounding-box hierarchy over the vertices that the faces reference (unreferenced vertices are
// not part of the surface). Immutable after construction; queries are thread-safe.
class VertexBoxTree {
 public:
  explicit VertexBoxTree(const TriangleMesh& mesh);

  // True if every referenced vertex v has (v - p) . n <= tau as computed in double, with a
  // margin of 1e-12 times the coordinate scale subtracted from tau so that round-off in the dot
  // products can only make the answer "no". An empty mesh gives true.
  bool AllBelow(const Vec3& p, const Vec3& n, double tau) const;

  int64_t point_count() const { return static_cast<int64_t>(points_.size()); }

 private:
  struct Node {
    Vec3 lo, hi;
    int32_t begin = 0;   // leaves: first point; inner nodes: unused
    int32_t count = 0;   // leaves: number of points; inner nodes: 0
    int32_t right = 0;   // inner nodes: index of the second child (the first is this + 1)
  };
  int32_t Build(int32_t begin, int32_t end);

  std::vector<Vec3> points_;  // reordered so that every leaf holds a contiguous range
  std::vector<Node> nodes_;
  double scale_ = 0.0;        // largest absolute coordinate
};

}  // namespace sp::visibility_internal

#endif  // SETUP_PLANNER_CORE_VISIBILITY_SUPPORT_PLANE_H_
