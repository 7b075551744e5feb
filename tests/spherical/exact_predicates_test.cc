// Exact predicates against exact integer arithmetic: small-integer vectors scaled by powers of
// two have exactly representable products, so __int128 gives the true signs. Many inputs are
// exactly degenerate (zero components, repeated or coplanar vectors), which is where the
// floating-point filters fail and the expansion arithmetic decides.
#include "core/spherical/exact_predicates.h"

#include <cstdint>
#include <random>

#include "gtest/gtest.h"

namespace sp {
namespace {

struct IVec {
  int64_t x, y, z;
};

int Sign(__int128 v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }
__int128 IDot(const IVec& a, const IVec& b) { return __int128{a.x} * b.x + __int128{a.y} * b.y + __int128{a.z} * b.z; }
IVec ICross(const IVec& a, const IVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Components in [-range, range]; often zero, often copies of one another (degenerate).
IVec RandomIVec(std::mt19937_64& rng, int64_t range) {
  auto c = [&]() -> int64_t {
    if (rng() % 3 == 0) return 0;
    return static_cast<int64_t>(rng() % (2 * range + 1)) - range;
  };
  return {c(), c(), c()};
}

// v * 2^shift (exact in doubles).
Vec3 ToVec(const IVec& v, int shift) {
  return {std::ldexp(double(v.x), shift), std::ldexp(double(v.y), shift), std::ldexp(double(v.z), shift)};
}

TEST(ExactPredicates, MatchIntegerArithmeticOnDegenerateInputs) {
  std::mt19937_64 rng(31337);
  int zero_orientations = 0, zero_cross_dots = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const int64_t range = trial % 2 ? 3 : 1000000;  // tiny ranges make exact zeros common
    IVec a = RandomIVec(rng, range), b = RandomIVec(rng, range), c = RandomIVec(rng, range), d = RandomIVec(rng, range);
    if (trial % 5 == 0) c = {a.x + b.x, a.y + b.y, a.z + b.z};  // coplanar with a and b
    if (trial % 7 == 0) d = a;                                  // repeated vector
    // Different power-of-two scales per vector change no sign.
    const int sa = static_cast<int>(rng() % 41) - 20, sb = static_cast<int>(rng() % 41) - 20,
              sc = static_cast<int>(rng() % 41) - 20, sd = static_cast<int>(rng() % 41) - 20;
    const Vec3 fa = ToVec(a, sa), fb = ToVec(b, sb), fc = ToVec(c, sc), fd = ToVec(d, sd);
    const int orientation = Sign(IDot(ICross(a, b), c));
    ASSERT_EQ(OrientationSign(fa, fb, fc), orientation) << "trial " << trial;
    ASSERT_EQ(DotSign(fa, fc), Sign(IDot(a, c))) << "trial " << trial;
    // (a x b) . (c x d) by Binet-Cauchy in integers (values up to ~1e24 fit __int128).
    const __int128 cd = IDot(a, c) * IDot(b, d) - IDot(a, d) * IDot(b, c);
    ASSERT_EQ(CrossDotSign(fa, fb, fc, fd), Sign(cd)) << "trial " << trial;
    const IVec ab = ICross(a, b);
    ASSERT_EQ(AreParallel(fa, fb), ab.x == 0 && ab.y == 0 && ab.z == 0) << "trial " << trial;
    zero_orientations += orientation == 0 ? 1 : 0;
    zero_cross_dots += Sign(cd) == 0 ? 1 : 0;
  }
  // The degenerate (exactly zero) cases were really exercised.
  EXPECT_GT(zero_orientations, 40000);
  EXPECT_GT(zero_cross_dots, 20000);
}

TEST(ExactPredicates, DecideNearlyDegenerateRoundedInputs) {
  // c = a + b rounded: det[a b c] is tiny and its sign depends on the rounding; the double
  // filter cannot decide, so the exact paths must agree with each other under permutation.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec3 a{g(rng), g(rng), g(rng)}, b{g(rng), g(rng), g(rng)};
    const Vec3 c = a * 0.3 + b * 0.7;
    const int s = OrientationSign(a, b, c);
    ASSERT_EQ(OrientationSign(b, c, a), s);
    ASSERT_EQ(OrientationSign(b, a, c), -s);
    ASSERT_EQ(OrientationSign(-a, b, c), -s);
    ASSERT_EQ(CrossDotSign(a, b, a, b) > 0, !AreParallel(a, b));
  }
}

}  // namespace
}  // namespace sp
