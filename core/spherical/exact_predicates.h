// Exact sign predicates on double-precision direction vectors, shared by the spherical polygon
// code and the MHP sweep (Tang & Liu 2005, §3.3 and §4.3: every membership of a normal in a side, and
// every angular comparison around a pivot, is one of these signs). The results are the signs of
// the real-number expressions evaluated on the given doubles: no tolerance, no rounding error.
// CGAL (Epick filtered predicates and an exact rational fallback) is used only in the .cc file.
#ifndef SETUP_PLANNER_CORE_SPHERICAL_EXACT_PREDICATES_H_
#define SETUP_PLANNER_CORE_SPHERICAL_EXACT_PREDICATES_H_

#include "core/common/vec3.h"

namespace sp {

// Sign (-1, 0, +1) of (a x b) . c, i.e. det[a b c] (CGAL::orientation of three vectors).
int OrientationSign(const Vec3& a, const Vec3& b, const Vec3& c);

// Sign of a . b.
int DotSign(const Vec3& a, const Vec3& b);

// Sign of (a x b) . (c x d) = (a.c)(b.d) - (a.d)(b.c) (Binet-Cauchy), evaluated exactly.
// With a = c this is the sign of d against the projection of b onto the plane orthogonal to a.
int CrossDotSign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// a x b == 0 exactly (parallel or antiparallel, or one of them zero).
bool AreParallel(const Vec3& a, const Vec3& b);

// Non-zero vectors pointing in exactly the same direction.
inline bool SameDirection(const Vec3& a, const Vec3& b) { return AreParallel(a, b) && DotSign(a, b) > 0; }
// Non-zero vectors pointing in exactly opposite directions.
inline bool OppositeDirection(const Vec3& a, const Vec3& b) { return AreParallel(a, b) && DotSign(a, b) < 0; }

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_SPHERICAL_EXACT_PREDICATES_H_
