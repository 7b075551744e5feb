// Internal to core/spherical: exact signs of small polynomials in doubles by floating-point
// expansion arithmetic (Dekker's product splitting and Knuth's two-sum, accumulated as a
// non-overlapping expansion in the manner of Shewchuk, "Adaptive precision floating-point
// arithmetic and fast robust geometric predicates", 1997). The predicates of
// exact_predicates.h fall back here when their floating-point filter cannot decide, which
// happens whenever the exact value is zero: three coplanar normals with zero components
// (z = 0 on every side face of a prism), or the repeated constraint normals of neighbouring
// visibility duals. Every side membership of Tang & Liu 2005, §3.3 and §4.3, is decided with these signs.
//
// Each function returns false (and leaves *sign alone) when a non-zero input component lies
// outside [2^-120, 2^120]: there the error terms could underflow and the caller must use its
// slower exact path (CGAL). Inside that range the result is the sign of the real value.
#ifndef SETUP_PLANNER_CORE_SPHERICAL_EXPANSION_SIGN_H_
#define SETUP_PLANNER_CORE_SPHERICAL_EXPANSION_SIGN_H_

#include "core/common/vec3.h"

namespace sp::spherical_internal {

// Sign of det[a b c] = (a x b) . c.
bool ExpansionOrientationSign(const Vec3& a, const Vec3& b, const Vec3& c, int* sign);

// Sign of a . b.
bool ExpansionDotSign(const Vec3& a, const Vec3& b, int* sign);

// Sign of (a x b) . (c x d), as the Binet-Cauchy sum of products of 2x2 minors.
bool ExpansionCrossDotSign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int* sign);

// Whether a x b is exactly the zero vector.
bool ExpansionCrossIsZero(const Vec3& a, const Vec3& b, bool* zero);

}  // namespace sp::spherical_internal

#endif  // SETUP_PLANNER_CORE_SPHERICAL_EXPANSION_SIGN_H_
