// Private to core/visibility (no Embree type here, so tests may use it directly): the culled
// boundary pieces of the inflated part S_rho = {x : dist(x, mesh) <= rho} that
// accessibility_oracle.cc casts its configuration-space rays against (docs/ACCESSIBILITY.md,
// "Culled inflated scene"). The pieces are the offset faces (built in embree_scene.cc), native
// capsules for sharp, boundary and non-manifold edges, *strips* (the part of an edge's cylinder
// over its normal wedge, plus a margin) for the other edges, *patches* (the part of a vertex's
// sphere over its normal cone, plus a margin) for vertices whose edges are all strips, and native
// spheres where a patch would not be a cap of less than kMaxPatchCapRad.
//
// Soundness: every strip lies on the cylinder of radius rho about its segment and every patch on
// the sphere of radius rho about its vertex, so every point of a piece lies in the closed S_rho.
// Completeness: every boundary point of S_rho that a ray from outside can meet first lies on a
// piece (the argument is in docs/ACCESSIBILITY.md). Together: a ray from outside S_rho meets a
// piece iff it meets S_rho.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_INFLATED_PIECES_H_
#define SETUP_PLANNER_CORE_VISIBILITY_INFLATED_PIECES_H_

#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/angles.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mesh/edge_uses.h"
#include "core/mesh/triangle_mesh.h"

namespace sp::visibility_internal {

// The allocator of the large piece arrays: resize() leaves new elements unwritten (the pieces
// are trivially copyable and every element is assigned afterwards), so that the arrays are
// first touched by the parallel copies that fill them, not by a serial value-initialisation.
template <typename T>
struct FillLaterAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = FillLaterAllocator<U>;
  };
  FillLaterAllocator() = default;
  template <typename U>
  FillLaterAllocator(const FillLaterAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U*) noexcept {
    static_assert(std::is_trivially_copyable_v<U> && std::is_trivially_destructible_v<U>);
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <typename T>
using PieceArray = std::vector<T, FillLaterAllocator<T>>;

// Wedges wider than this keep a native capsule: a wide strip's box is almost a capsule's and a
// user primitive costs more per test than Embree's native curve.
inline constexpr double kMaxStripWedgeRad = 60.0 * kDegToRad;
// Vertex cones not inside a cap of this half-angle get a native sphere.
inline constexpr double kMaxPatchCapRad = 60.0 * kDegToRad;
// Vertices with more incident edges get a native sphere (the cone's extreme rays are found by
// testing all pairs of edges, O(valence^3)).
inline constexpr int kMaxPatchValence = 48;

// Points a + s (b - a) + rho u with s in [0, 1], |u| = 1, u . (b - a) = 0 and u . axis >=
// cos_limit (axis is a unit vector perpendicular to b - a).
struct Strip {
  int32_t a = 0;
  int32_t b = 0;
  Vec3 axis;
  double cos_limit = 1.0;
  // Copies of vertices[a] and vertices[b] - vertices[a]: the ray loop reads one record.
  Vec3 origin;
  Vec3 edge;
};

// Points v + rho u with |u| = 1 and u . axis >= cos_limit (axis a unit vector).
struct Patch {
  int32_t v = 0;
  Vec3 axis;
  double cos_limit = 1.0;
  Vec3 centre;  // copy of vertices[v]
};

// Strips and patches as Embree sees them: one user primitive per group instead of one per piece,
// so the BVH over the pieces has about a third as many primitives (its build was most of the
// inflated scene's commit). A group is the strips whose edge has its lower index at one vertex
// and that vertex's patches, at most kMaxGroupPieces of them; where the radius exceeds the edge
// lengths the group's box is barely larger than one piece's. [lo, hi] is the union of the pieces'
// boxes, padded and rounded outwards to float (a ray that hits a piece in double precision always
// enters the box), so the grouping changes no answer.
inline constexpr int kMaxGroupPieces = 8;
struct PieceGroup {
  float lo[3];
  float hi[3];
  int32_t strip_begin = 0, strip_end = 0;  // strips[strip_begin, strip_end)
  int32_t patch_begin = 0, patch_end = 0;  // patches[patch_begin, patch_end)
};

struct InflatedPieces {
  double radius = 0.0;                                // rho
  double margin_rad = 0.0;                            // angular margin added to every wedge and cone
  std::vector<std::pair<int32_t, int32_t>> capsules;  // edges (vertex pairs) kept as capsules
  std::vector<int32_t> spheres;                       // vertices that get a full native sphere
  PieceArray<Strip> strips;
  PieceArray<Patch> patches;
  PieceArray<PieceGroup> groups;  // every strip and patch in exactly one group, in order
  int64_t culled_edges = 0;       // concave edges of one-sided scenes: no piece at all
  int64_t culled_vertices = 0;    // vertices with an empty normal cone: no piece at all
};

// The pieces (except the offset faces) for `mesh` inflated by `radius` > 0. `uses` is
// SortedEdgeUses(mesh). `extent` is the oracle's E (it sets the float margin). `two_sided`: the
// mesh is not closed and consistently oriented, so both sides are outside. `full_capsules`: one
// capsule per unique edge and nothing else (the previous construction, kept for comparison in
// tests and benchmarks). Edges and vertices are processed in parallel ranges (oneTBB) and
// concatenated in order: the result does not depend on scheduling. Errors: Cancelled /
// DeadlineExceeded from `stop`, polled between ranges.
absl::StatusOr<InflatedPieces> BuildInflatedPieces(const TriangleMesh& mesh, const std::vector<EdgeUse>& uses,
                                                   double radius, double extent, bool two_sided, bool full_capsules,
                                                   const StopToken& stop);
// The same, computing the edge table, without a stop token (tests).
InflatedPieces BuildInflatedPieces(const TriangleMesh& mesh, double radius, double extent, bool two_sided,
                                   bool full_capsules);

// Smallest t in [t_near, t_far] at which the ray o + t d meets the piece, computed in double;
// false if none. Both roots of the cylinder / sphere are tried: a ray may enter the full
// cylinder outside the strip and meet the strip at the far root. `normal` (optional) is the
// unnormalised outward normal at the hit.
bool IntersectStrip(const InflatedPieces& pieces, const Strip& strip, const Vec3& o, const Vec3& d, double t_near,
                    double t_far, double* t_hit, Vec3* normal);
bool IntersectPatch(const InflatedPieces& pieces, const Patch& patch, const Vec3& o, const Vec3& d, double t_near,
                    double t_far, double* t_hit, Vec3* normal);

// Axis-aligned bounds (double, not yet padded) of a piece. Computed from the piece's own copies
// of its vertices (Strip::origin and edge, Patch::centre), which its intersection test uses.
void StripBounds(const InflatedPieces& pieces, const Strip& strip, Vec3* lo, Vec3* hi);
void PatchBounds(const InflatedPieces& pieces, const Patch& patch, Vec3* lo, Vec3* hi);

}  // namespace sp::visibility_internal

#endif  // SETUP_PLANNER_CORE_VISIBILITY_INFLATED_PIECES_H_
