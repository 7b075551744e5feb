#include "core/spherical/expansion_sign.h"

#include <cmath>

#include "core/common/status_macros.h"

namespace sp::spherical_internal {
namespace {

// Components outside this range could make an error term underflow (products of up to four
// components and their error terms stay far above 2^-1022) or the splitter overflow.
constexpr double kMinMagnitude = 0x1p-120;
constexpr double kMaxMagnitude = 0x1p120;

bool InRange(double v) {
  const double a = std::fabs(v);
  return v == 0.0 || (a >= kMinMagnitude && a <= kMaxMagnitude);
}
bool InRange(const Vec3& v) { return InRange(v.x) && InRange(v.y) && InRange(v.z); }

// Knuth's branch-free two-sum: s + err == a + b exactly.
inline void TwoSum(double a, double b, double* s, double* err) {
  *s = a + b;
  const double bv = *s - a;
  const double av = *s - bv;
  *err = (a - av) + (b - bv);
}

// Veltkamp's splitting: a == hi + lo with both halves of at most 26 significant bits.
inline void Split(double a, double* hi, double* lo) {
  const double c = 134217729.0 * a;  // 2^27 + 1
  *hi = c - (c - a);
  *lo = a - *hi;
}

// Dekker's two-product: p + err == a * b exactly (no FMA needed; the target is baseline x86-64
// and the library is compiled with -ffp-contract=off so no step is fused).
inline void TwoProduct(double a, double b, double* p, double* err) {
  *p = a * b;
  double ah, al, bh, bl;
  Split(a, &ah, &al);
  Split(b, &bh, &bl);
  *err = ((ah * bh - *p) + ah * bl + al * bh) + al * bl;
}

// A non-overlapping expansion in increasing magnitude (Shewchuk's Grow-Expansion with zero
// elimination): its value is the exact sum of everything added, its sign that of its last
// component.
class Expansion {
 public:
  void Add(double b) {
    if (b == 0.0) return;
    double q = b;
    int out = 0;
    for (int i = 0; i < size_; ++i) {
      double s, h;
      TwoSum(q, e_[i], &s, &h);
      q = s;
      if (h != 0.0) e_[out++] = h;
    }
    if (q != 0.0) e_[out++] = q;
    SP_CHECK(out <= kCapacity);
    size_ = out;
  }
  void AddProduct(double a, double b) {
    double p, err;
    TwoProduct(a, b, &p, &err);
    Add(err);
    Add(p);
  }
  int Sign() const { return size_ == 0 ? 0 : (e_[size_ - 1] > 0 ? 1 : -1); }
  int size() const { return size_; }
  double operator[](int i) const { return e_[i]; }

 private:
  // Non-overlapping components of a sum of k doubles number at most k; the largest sum built
  // here has 3 * 2 * 4 * 4 = 96 product halves, and a double's exponent range bounds any
  // non-overlapping expansion to about 40 components anyway.
  static constexpr int kCapacity = 128;
  double e_[kCapacity];
  int size_ = 0;
};

// u_i v_j - u_j v_i as an expansion.
Expansion Minor(const Vec3& u, const Vec3& v, int i, int j) {
  Expansion m;
  m.AddProduct(u[i], v[j]);
  m.AddProduct(-u[j], v[i]);
  return m;
}

}  // namespace

bool ExpansionOrientationSign(const Vec3& a, const Vec3& b, const Vec3& c, int* sign) {
  if (!InRange(a) || !InRange(b) || !InRange(c)) return false;
  // det = sum over the cyclic index triples of a_i * (b_j c_k - b_k c_j).
  Expansion det;
  for (int i = 0; i < 3; ++i) {
    if (a[i] == 0.0) continue;
    const Expansion m = Minor(b, c, (i + 1) % 3, (i + 2) % 3);
    for (int t = 0; t < m.size(); ++t) det.AddProduct(a[i], m[t]);
  }
  *sign = det.Sign();
  return true;
}

bool ExpansionDotSign(const Vec3& a, const Vec3& b, int* sign) {
  if (!InRange(a) || !InRange(b)) return false;
  Expansion dot;
  for (int i = 0; i < 3; ++i) dot.AddProduct(a[i], b[i]);
  *sign = dot.Sign();
  return true;
}

bool ExpansionCrossDotSign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int* sign) {
  if (!InRange(a) || !InRange(b) || !InRange(c) || !InRange(d)) return false;
  // (a x b) . (c x d) = sum over i < j of M_ij(a, b) M_ij(c, d) (Binet-Cauchy).
  Expansion value;
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (const auto& p : pairs) {
    const Expansion m1 = Minor(a, b, p[0], p[1]);
    if (m1.size() == 0) continue;
    const Expansion m2 = Minor(c, d, p[0], p[1]);
    for (int s = 0; s < m1.size(); ++s) {
      for (int t = 0; t < m2.size(); ++t) value.AddProduct(m1[s], m2[t]);
    }
  }
  *sign = value.Sign();
  return true;
}

bool ExpansionCrossIsZero(const Vec3& a, const Vec3& b, bool* zero) {
  if (!InRange(a) || !InRange(b)) return false;
  *zero = Minor(a, b, 1, 2).Sign() == 0 && Minor(a, b, 2, 0).Sign() == 0 && Minor(a, b, 0, 1).Sign() == 0;
  return true;
}

}  // namespace sp::spherical_internal
