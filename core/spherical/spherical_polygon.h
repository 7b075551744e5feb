// Closed convex regions of the unit sphere given as intersections of half-spaces through the
// origin: the duals V*_i of the MHP problem (Tang & Liu 2005, §3.3) and the visibility cones that the
// visibility stage intersects into cluster duals (Tang & Liu 2005, §4). Used by core/visibility
// (building and intersecting duals) and core/mhp (side feasibility and the optimal direction of
// one side, Tang & Liu 2005, Appendix B).
//
// Every sign that decides membership, emptiness, clipping or the combinatorial shape is computed
// exactly from the double-precision input normals (CGAL exact predicates, kept inside the .cc
// files of this module). Only the returned coordinates (vertices, closest points) are rounded.
#ifndef SETUP_PLANNER_CORE_SPHERICAL_SPHERICAL_POLYGON_H_
#define SETUP_PLANNER_CORE_SPHERICAL_SPHERICAL_POLYGON_H_

#include <optional>
#include <vector>

#include "core/common/vec3.h"

namespace sp {

// Closed convex region of the unit sphere {d : |d| = 1, h_k . d >= 0 for every k}.
//
// Degenerate regions are first-class: a single point, a pair of antipodal points, an arc, a
// semicircle, a great circle, a lune, a hemisphere and the whole sphere are all non-empty.
// A value type; copies are independent. Thread-compatible (const methods may run concurrently).
class SphericalPolygon {
 public:
  // The whole sphere (no half-space).
  SphericalPolygon();
  // {d : pole . d >= 0}; a zero pole gives the whole sphere. `pole` need not be unit.
  static SphericalPolygon Hemisphere(const Vec3& pole);
  // Intersection of {d : h . d >= 0} over `normals` (any lengths; zero vectors constrain nothing).
  // Precondition: finite components (SP_CHECK).
  static SphericalPolygon FromHalfspaces(std::vector<Vec3> normals);

  // Constraint normals that define exactly this region (redundant ones are dropped when the
  // region has non-empty interior; they are the input vectors, or their exact negations, never
  // rounded constructions). Counter-clockwise edge order seen from outside when the region is
  // a proper polygon. Empty for the whole sphere; for an empty region a non-empty set.
  const std::vector<Vec3>& halfspaces() const { return halfspaces_; }

  SphericalPolygon Intersect(const SphericalPolygon& other) const;
  // this ∩ {d : h . d >= 0}.
  SphericalPolygon Clip(const Vec3& h) const;

  bool IsEmpty() const { return kind_ == Kind::kEmpty; }
  bool IsWholeSphere() const { return kind_ == Kind::kSphere; }
  // True when the region has non-empty interior and lies in an open hemisphere (>= 3 edges).
  bool IsProperPolygon() const { return kind_ == Kind::kProper; }

  // Whether the direction d (any length > 0) lies in the region; sign decided exactly.
  bool Contains(const Vec3& d) const;

  // The feasible unit vector N maximising target . N (= geodesically closest point to target
  // when target is outside, per Appendix B); std::nullopt when empty. A zero target returns some
  // point of the region. Which candidate (interior, edge, vertex) is feasible is decided exactly;
  // the value is rounded.
  std::optional<Vec3> ClosestPoint(const Vec3& target) const;

  // Unit vertex directions, counter-clockwise seen from outside for a proper polygon; the one or
  // two endpoints of a point or arc region; the two corners of a lune; empty otherwise.
  std::vector<Vec3> Vertices() const;

 private:
  enum class Kind { kEmpty, kSphere, kProper, kDegenerate };

  // Re-derives kind_ and halfspaces_ from an arbitrary constraint list (O(k^3), exact).
  static SphericalPolygon Analyze(std::vector<Vec3> normals);

  Kind kind_ = Kind::kSphere;
  std::vector<Vec3> halfspaces_;
};

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_SPHERICAL_SPHERICAL_POLYGON_H_
