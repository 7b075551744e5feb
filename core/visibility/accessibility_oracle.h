// Tool accessibility of surface points by configuration-space ray casting: the visibility test
// behind V(p) in Tang & Liu 2005, §3.2 (with the tool size of footnote 3). Pipeline stage
// SurfaceSamples -> Accessibility; core/plan builds one oracle per (mesh, tool) and queries it
// from many threads; core/visibility's maps and cones are built on it.
//
// Definition (docs/ACCESSIBILITY.md): the point p with outward unit normal n is accessible from
// the unit direction d (part -> spindle) iff the swept ball {c + t d + x : t >= 0, |x| <= r},
// c = p + r n, sinks at most the machining tolerance delta into the part, its own face included:
// d . n >= -delta / D (D the part's diameter bound, so a tool sloping into its own face sinks at
// most delta over any travel within the part) and the ball keeps distance >= r - delta from
// every triangle.
// With a length L only t in [0, L] counts; a holder of radius R_h is the swept ball of radius R_h
// starting at c + L d. A point whose ball at t = 0 already overlaps the part is accessible from
// nowhere.
//
// Tolerance policy: delta = max(relative_to_radius * r, relative_to_extent * E, absolute) with E
// the larger of the bounding-box diagonal and the largest absolute coordinate. The ball centre
// is c = p + max(r, delta) n and the required clearance is r_s = max(r - delta, 0): the point's
// own face is then delta away from the inflated surface the ray starts next to, so float round-off
// in Embree cannot produce a self-hit, and faceted concave surfaces that a smooth surface would
// admit are not rejected for being a hair too tight. For r = 0 this is a ray from p + delta n
// that must not cross any triangle.
//
// Culling: a sample whose tangent plane has the whole part below it (within delta) is accessible
// from its whole hemisphere and casts nothing (support_plane.h; exact, so answers do not change).
//
// Construction: a ray from c along d is cast against the part inflated by r_s: offset faces, and
// on edges and vertices only the pieces of cylinders and spheres that can be the first boundary
// point a ray from outside meets (strips over the edges' normal wedges, patches over the
// vertices' normal cones, native capsules for sharp, boundary and non-manifold edges; see
// docs/ACCESSIBILITY.md). A ray that starts outside the inflated part misses them iff the swept
// ball keeps clearance r_s. The start is checked explicitly: the distance from c to the mesh is
// computed with an Embree point query on the plain triangles (exact double-precision
// point-triangle distances), so starts inside the inflated part are never traced.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_ACCESSIBILITY_ORACLE_H_
#define SETUP_PLANNER_CORE_VISIBILITY_ACCESSIBILITY_ORACLE_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"
#include "core/visibility/tool.h"

namespace sp {

struct AccessTolerance {
  double relative_to_radius = 1e-3;  // fraction of r forgiven (tessellation of concave surfaces)
  double relative_to_extent = 1e-5;  // fraction of the part size E (Embree computes in float)
  double absolute = 0.0;             // machining tolerance in mesh units
};

struct AccessQuery {
  Vec3 point;      // p on the surface
  Vec3 normal;     // outward unit normal n at p
  Vec3 direction;  // unit tool direction d (normalised again internally)
};

// How the inflated scene is built; the default is the culled construction.
struct AccessSceneOptions {
  // One native capsule per unique edge and nothing else (the earlier construction, whose cost per
  // ray grows with (r / edge length)^2): kept so tests and benchmarks can compare the two.
  bool full_capsules = false;
  // Before casting, test whether the whole part lies below the sample's tangent plane (within
  // delta; support_plane.h): such a sample is accessible from its whole hemisphere without a
  // ray. Exact, so it changes no answer; off only to measure the casts themselves. Used by
  // AccessibleDirections calls with 4 or more directions (fewer rays cost less than the test).
  bool support_plane_culling = true;
};

// Counts of the tool scene's pieces (the scene inflated by r_s).
struct AccessSceneStats {
  int64_t triangles = 0;        // offset triangles (plain triangles when r = 0)
  int64_t capsules = 0;         // native capsules: sharp, boundary and non-manifold edges
  int64_t spheres = 0;          // native spheres: point-like faces, vertices whose cone is not a cap
  int64_t strips = 0;           // cylinder strips over the normal wedges of smooth manifold edges
  int64_t patches = 0;          // sphere caps over the normal cones of vertices without capsules
  int64_t culled_edges = 0;     // concave edges of closed parts: no piece needed
  int64_t culled_vertices = 0;  // vertices with an empty normal cone: no piece needed
  bool two_sided = false;       // offsets on both sides (the mesh is not closed and consistent)
};

// What AccessibilityOracle::AccessibleDirections decides about a point before its rays (the
// normalised normal, the ball centre, the tangent-plane test and the start check), kept so that
// calls for the same point from several direction sets ask each question once: the plan serves
// the same samples from the search's extra directions and from every refinement trial. Made by
// PrepareStart; the two tests are answered when a call first needs them. One thread at a time.
struct AccessStart {
  Vec3 point;
  Vec3 n;                   // Normalized(normal)
  Vec3 centre;              // point + n * centre_offset()
  bool usable = false;      // point and n finite, n non-zero
  int8_t below_plane = -1;  // BelowTangentPlane(point, n): -1 not asked yet, else 0 or 1
  int8_t start_clear = -1;  // StartClear(point, normal): -1 not asked yet, else 0 or 1
};

class AccessibilityOracle {
 public:
  // Builds the scenes for `mesh` (#V vertices, #F faces) and `tool`. The oracle keeps no
  // reference to `mesh`. Cost: O(#F log #F) time; memory linear in #F (a double copy of the
  // mesh, the plain triangles, 1 or 2 offset triangles per face, a strip or capsule per edge,
  // a patch per smooth vertex, and the tangent-plane test's tree of about 80 bytes per vertex).
  // Errors: InvalidArgument for an empty mesh, bad indices or coordinates (naming the face or
  // vertex), or a bad tool (negative / non-finite radius or length, a holder without a length);
  // Internal if Embree fails; Cancelled/DeadlineExceeded from `stop`.
  static absl::StatusOr<std::unique_ptr<AccessibilityOracle>> Build(const TriangleMesh& mesh, const ToolSpec& tool,
                                                                    const AccessTolerance& tolerance = {},
                                                                    const StopToken& stop = {});
  // The same with a choice of scene construction (the answers agree; only the cost differs).
  static absl::StatusOr<std::unique_ptr<AccessibilityOracle>> Build(const TriangleMesh& mesh, const ToolSpec& tool,
                                                                    const AccessTolerance& tolerance,
                                                                    const AccessSceneOptions& scene,
                                                                    const StopToken& stop = {});
  // The same, keeping `mesh` itself (shared) instead of its double copy: a caller that holds the
  // mesh for longer than the oracle saves #F x 12 + #V x 24 bytes. The answers are the same.
  static absl::StatusOr<std::unique_ptr<AccessibilityOracle>> Build(std::shared_ptr<const TriangleMesh> mesh,
                                                                    const ToolSpec& tool,
                                                                    const AccessTolerance& tolerance,
                                                                    const AccessSceneOptions& scene,
                                                                    const StopToken& stop = {});
  ~AccessibilityOracle();
  AccessibilityOracle(const AccessibilityOracle&) = delete;
  AccessibilityOracle& operator=(const AccessibilityOracle&) = delete;

  const ToolSpec& tool() const;
  double tolerance() const;                // delta, mesh units
  double clearance_radius() const;         // r_s = max(r - delta, 0)
  double holder_clearance_radius() const;  // max(R_h - delta, 0), 0 without a holder
  double centre_offset() const;            // max(r, delta): c = p + centre_offset() n
  // delta / D, D twice the largest distance of a vertex from the vertices' mean (unchanged by
  // turning or moving the part): condition 1 is d . n >= -grazing_slope().
  double grazing_slope() const;
  // Condition 1 for unit vectors: Dot(unit_direction, unit_normal) >= -grazing_slope(). Every
  // consumer that pre-filters directions by their side of a face asks this, so that none drops
  // a direction the oracle would accept. Thread-safe.
  bool Facing(const Vec3& unit_direction, const Vec3& unit_normal) const;
  const AccessSceneStats& stats() const;

  // The t = 0 ball at p + centre_offset() n keeps clearance r_s from every triangle. False means
  // "accessible from nowhere". Thread-safe.
  bool StartClear(const Vec3& point, const Vec3& normal) const;

  // Every triangle lies at most centre_offset() - r_s (less a round-off margin) above the plane
  // through `point` with normal `normal`: then the start is clear and every direction d with
  // d . n >= 0 is accessible (a holder is still checked per direction), and no ray is needed.
  // Always false when the oracle was built with support_plane_culling off. Thread-safe.
  bool BelowTangentPlane(const Vec3& point, const Vec3& normal) const;

  // The definition above for one direction. A zero or non-finite direction is not accessible.
  // Thread-safe; about one ray (two with a holder) plus one point query.
  bool Accessible(const Vec3& point, const Vec3& normal, const Vec3& direction) const;

  // out[i] = Accessible(point, normal, directions[i]) for i < count, with the start checked once
  // and the rays traced as one stream (rtcOccluded1M). `out` holds `count` bytes. Thread-safe.
  void AccessibleDirections(const Vec3& point, const Vec3& normal, const Vec3* directions, int64_t count,
                            uint8_t* out) const;

  // The start of AccessibleDirections(point, normal, ...), for AccessibleUnitDirections.
  AccessStart PrepareStart(const Vec3& point, const Vec3& normal) const;

  // AccessibleDirections(point, normal, directions, count, out) where `start` =
  // PrepareStart(point, normal) and units[i] = Normalized(directions[i]) (what that call
  // computes from each direction before anything else): the same answers, with the start's
  // tests asked at most once over every call with the same `start`. Thread-safe for distinct
  // `start`s.
  void AccessibleUnitDirections(AccessStart& start, const Vec3* units, int64_t count, uint8_t* out) const;

  // Several points along one unit direction, their rays traced as one stream: out[i] is the
  // answer AccessibleUnitDirections(*starts[i], units, call_counts[i], ...) gives for the
  // element `unit` of `units` (a call of call_counts[i] directions; the count decides whether
  // the tangent-plane test is asked). Neighbouring points along one direction traverse the same
  // parts of the scene, which costs less than rays from one point in many directions.
  // Thread-safe for distinct starts.
  void AccessibleAlong(AccessStart* const* starts, const int64_t* call_counts, int64_t m, const Vec3& unit,
                       uint8_t* out) const;

  // StartClear(point, normal) for a prepared start, the answer kept in `start`.
  bool StartClear(AccessStart& start) const;

  // The same for a start about to answer a call of `call_count` directions: when that call asks
  // the tangent-plane test (AccessibleUnitDirections' rule) and it succeeds, the start is clear
  // without its point query (BelowTangentPlane), so the test is asked first.
  bool StartClearForCall(AccessStart& start, int64_t call_count) const;

  // StartClear(point, normal), and when it is true also AccessibleDirections(point, normal,
  // directions, count, out) (else `out` is all 0), with the start ball's point query made once
  // instead of twice: the answers are those of the two calls. Thread-safe.
  bool StartClearAndAccessibleDirections(const Vec3& point, const Vec3& normal, const Vec3* directions, int64_t count,
                                         uint8_t* out) const;
  // The same with units[i] = Normalized(directions[i]) given instead of the directions (what
  // the call computes from each direction first), so that a caller with one direction set for
  // many points normalises it once.
  bool StartClearAndAccessibleUnitDirections(const Vec3& point, const Vec3& normal, const Vec3* units, int64_t count,
                                             uint8_t* out) const;

  // out[i] = Accessible(queries[i]...) computed in parallel with oneTBB; the result does not
  // depend on scheduling. Errors: Cancelled/DeadlineExceeded from `stop` (out is then partial).
  absl::Status AccessibleBatch(const std::vector<AccessQuery>& queries, std::vector<uint8_t>* out,
                               const StopToken& stop = {}) const;

  struct Impl;

 private:
  explicit AccessibilityOracle(std::unique_ptr<Impl> impl);
  // Both Build()s: with `copy_mesh` the oracle keeps a copy of *mesh (which it must not keep).
  static absl::StatusOr<std::unique_ptr<AccessibilityOracle>> BuildShared(std::shared_ptr<const TriangleMesh> mesh,
                                                                          bool copy_mesh, const ToolSpec& tool,
                                                                          const AccessTolerance& tolerance,
                                                                          const AccessSceneOptions& scene,
                                                                          const StopToken& stop);
  std::unique_ptr<Impl> impl_;
};

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_VISIBILITY_ACCESSIBILITY_ORACLE_H_
