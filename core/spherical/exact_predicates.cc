// The only translation unit of the project that includes CGAL (a CGAL translation unit
// is slow to compile and needs much memory).
#include "core/spherical/exact_predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>

#include <cmath>
#include <limits>

#include "core/spherical/expansion_sign.h"

namespace sp {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KVector = Kernel::Vector_3;

KVector ToCgal(const Vec3& v) { return KVector(v.x, v.y, v.z); }

int ToInt(CGAL::Sign s) { return s == CGAL::POSITIVE ? 1 : (s == CGAL::NEGATIVE ? -1 : 0); }

}  // namespace

int OrientationSign(const Vec3& a, const Vec3& b, const Vec3& c) {
  // Static filter (the sweep's hot path): det = a . (b x c) in doubles, with the bound on its
  // rounding error taken from the permanent (Shewchuk's orient3d bound is 7.8e-16 * permanent;
  // 8 eps = 1.8e-15 leaves a margin). Uncertain cases go to CGAL's exact filtered predicate.
  const double bc_x = b.y * c.z - b.z * c.y;
  const double bc_y = b.z * c.x - b.x * c.z;
  const double bc_z = b.x * c.y - b.y * c.x;
  const double det = a.x * bc_x + a.y * bc_y + a.z * bc_z;
  const double permanent = std::fabs(a.x) * (std::fabs(b.y * c.z) + std::fabs(b.z * c.y)) +
                           std::fabs(a.y) * (std::fabs(b.z * c.x) + std::fabs(b.x * c.z)) +
                           std::fabs(a.z) * (std::fabs(b.x * c.y) + std::fabs(b.y * c.x));
  constexpr double kRel = 8.0 * std::numeric_limits<double>::epsilon();
  // The lower cut keeps underflow (where the relative bound fails) on the exact path.
  if (std::fabs(det) > kRel * permanent && permanent > 1e-200) return det > 0 ? 1 : -1;
  // Undecided (in practice: exactly zero, e.g. coplanar normals or a repeated vector): exact
  // expansion arithmetic, about 50 times cheaper than CGAL's multi-precision fallback.
  int sign = 0;
  if (spherical_internal::ExpansionOrientationSign(a, b, c, &sign)) return sign;
  return ToInt(CGAL::orientation(ToCgal(a), ToCgal(b), ToCgal(c)));
}

int DotSign(const Vec3& a, const Vec3& b) {
  // Static filter: with |error| <= 3u * sum |a_i b_i| (u = unit roundoff, plus a margin) the
  // double result already has the exact sign; only near-zero values go to CGAL.
  const double d = a.x * b.x + a.y * b.y + a.z * b.z;
  const double mag = std::fabs(a.x * b.x) + std::fabs(a.y * b.y) + std::fabs(a.z * b.z);
  constexpr double kRel = 8.0 * std::numeric_limits<double>::epsilon();
  if (std::fabs(d) > kRel * mag && mag > std::numeric_limits<double>::min() * 1e10) {
    return d > 0 ? 1 : -1;
  }
  int sign = 0;
  if (spherical_internal::ExpansionDotSign(a, b, &sign)) return sign;
  // CGAL::angle of two vectors is the sign of their scalar product (ACUTE/RIGHT/OBTUSE).
  switch (CGAL::angle(ToCgal(a), ToCgal(b))) {
    case CGAL::ACUTE:
      return 1;
    case CGAL::OBTUSE:
      return -1;
    default:
      return 0;
  }
}

int CrossDotSign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  {
    CGAL::Protect_FPU_rounding<true> guard;
    using I = CGAL::Interval_nt<false>;
    auto dot = [](const Vec3& u, const Vec3& v) -> I { return I(u.x) * I(v.x) + I(u.y) * I(v.y) + I(u.z) * I(v.z); };
    const I value = dot(a, c) * dot(b, d) - dot(a, d) * dot(b, c);
    const CGAL::Uncertain<CGAL::Sign> s = CGAL::sign(value);
    if (CGAL::is_certain(s)) return ToInt(CGAL::get_certain(s));
  }
  int sign = 0;
  if (spherical_internal::ExpansionCrossDotSign(a, b, c, d, &sign)) return sign;
  using Q = CGAL::Exact_rational;
  // Explicit return type: Exact_rational may be a Boost.Multiprecision type whose expression
  // templates would otherwise dangle.
  auto dot = [](const Vec3& u, const Vec3& v) -> Q {
    Q r = Q(u.x) * Q(v.x);
    r += Q(u.y) * Q(v.y);
    r += Q(u.z) * Q(v.z);
    return r;
  };
  const Q ac = dot(a, c), bd = dot(b, d), ad = dot(a, d), bc = dot(b, c);
  const Q value = ac * bd - ad * bc;
  return ToInt(CGAL::sign(value));
}

bool AreParallel(const Vec3& a, const Vec3& b) {
  // Filter: a component of a x b computed in doubles that exceeds its rounding-error bound
  // (one product error per term plus the subtraction, 4 eps leaves a margin) is non-zero.
  constexpr double kRel = 4.0 * std::numeric_limits<double>::epsilon();
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const double p = a[j] * b[k], q = a[k] * b[j];
    const double mag = std::fabs(p) + std::fabs(q);
    if (std::fabs(p - q) > kRel * mag && mag > 1e-200) return false;
  }
  bool zero = false;
  if (spherical_internal::ExpansionCrossIsZero(a, b, &zero)) return zero;
  // a x b == 0 iff the three points 0, a, b are collinear.
  const Kernel::Point_3 o(0, 0, 0);
  return CGAL::collinear(o, o + ToCgal(a), o + ToCgal(b));
}

}  // namespace sp
