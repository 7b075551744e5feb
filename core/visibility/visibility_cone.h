// Visibility cones: a convex spherical polygon inside each sample's sampled accessible set,
// the convex approximation of V(p) that Tang & Liu 2005, §4.2, assume ("V(ni) is usually
// approximated by a convex spherical polygon"). Pipeline stage Accessibility -> Duals; the duals
// of cluster_dual.h intersect these cones. Construction and guarantee: docs/ACCESSIBILITY.md.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_VISIBILITY_CONE_H_
#define SETUP_PLANNER_CORE_VISIBILITY_VISIBILITY_CONE_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/sampling/surface_samples.h"
#include "core/spherical/spherical_polygon.h"
#include "core/visibility/visibility_map.h"

namespace sp {

struct VisibilityCone {
  // Conservative: no blocked sampled direction (base or refined) lies in it
  // (SphericalPolygon::Contains, decided exactly), and it lies in the hemisphere d . n >= 0.
  // Empty when the sample is accessible from nowhere.
  SphericalPolygon region;
  Vec3 axis;                             // the accessible direction the cuts were built around
  bool accessible_from_nowhere = false;  // no sampled direction is accessible (or the ball overlaps)
  int cuts = 0;                          // great-circle cuts added for blocked directions
};

// Fits the cone of one sample with unit normal `normal` to its map. Thread-safe.
// Construction (docs/ACCESSIBILITY.md): start from Hemisphere(n); visit the blocked sampled
// directions b with b . n >= 0 nearest to an axis a first, and give each b still inside the cone
// a great-circle cut through b (tilted 1e-9 rad past it) that keeps a. In the gnomonic projection
// about a these are straight lines through the blocked points, so the cone is the convex polygon
// they bound. Cuts are perpendicular to the arc a -> b, or (second variant) the one of those and
// the cuts perpendicular to the arcs from b's 4 nearest accessible directions that keeps the most
// accessible directions. Axes tried: the accessible direction with the largest angular clearance
// and the accessible direction nearest n. Of the (up to) four cones the one containing the most
// accessible sampled directions wins (first on ties). Finally every blocked direction is checked
// with the exact SphericalPolygon::Contains and any survivor (only possible through rounding)
// gets a wider tilt. Cost O(A B) for the axis plus O(B k + k A) per variant for k cuts, plus the
// polygon's O(k^3) analysis.
VisibilityCone FitVisibilityCone(const VisibilityMap& map, const DirectionSet& directions, const Vec3& normal);

// Cones of all samples in parallel (oneTBB), element s for sample s, independent of
// scheduling. Errors: InvalidArgument if maps.size() != samples.size(); Cancelled /
// DeadlineExceeded from `stop`.
absl::StatusOr<std::vector<VisibilityCone>> FitVisibilityCones(const std::vector<VisibilityMap>& maps,
                                                               const SurfaceSamples& samples,
                                                               const DirectionSet& directions,
                                                               const StopToken& stop = {});

namespace visibility_internal {

// The first axis FitVisibilityCone tries (exposed for its test): of the accessible directions
// (non-empty), the one with the largest clearance min(angle to the nearest of `blocked`, angle
// above the plane d . n = 0), the first on ties. With no blocked direction the angle to the
// nearest is taken as pi.
Vec3 ClearestAccessibleDirection(const std::vector<Vec3>& accessible, const std::vector<Vec3>& blocked, const Vec3& n);

// Unit directions stored as three coordinate columns, for loops the compiler vectorises.
struct DirectionColumns {
  DirectionColumns() = default;
  explicit DirectionColumns(const std::vector<Vec3>& directions);
  void Assign(const std::vector<Vec3>& directions);
  size_t size() const { return x.size(); }
  std::vector<double> x, y, z;
};

// The number of directions d of `d` with Dot(h, d) >= 0 (each Dot evaluated as Dot does).
int64_t CountInside(const Vec3& h, const DirectionColumns& d);
// inside[i] &= Dot(h, d[i]) >= 0 for i in [begin, d.size()).
void KeepInside(const Vec3& h, const DirectionColumns& d, size_t begin, uint8_t* inside);
// The number of directions of `d` inside every half-space {x : h . x >= 0} of `cuts`.
int64_t CountInsideAll(const std::vector<Vec3>& cuts, const DirectionColumns& d);

// FitVisibilityCone's cuts for one axis (exposed for its test): Hemisphere(n) first, then one
// cut per blocked direction still inside, visited nearest to `axis` first (stable on ties).
// Each cut passes through b, tilted 1e-9 rad past it, perpendicular to the arc from the axis to
// b, or with `local` the best (most accessible directions kept, the first on ties) of that and
// the cuts perpendicular to the arcs from b's 4 nearest accessible directions that keep the axis
// strictly inside. `accessible_columns` holds `accessible`.
std::vector<Vec3> GreedyCuts(const Vec3& axis, const Vec3& n, const std::vector<Vec3>& accessible,
                             const DirectionColumns& accessible_columns, const std::vector<Vec3>& blocked, bool local);

}  // namespace visibility_internal
}  // namespace sp

#endif  // SETUP_PLANNER_CORE_VISIBILITY_VISIBILITY_CONE_H_
