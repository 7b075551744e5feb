#include "core/visibility/spatial_order.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sp::visibility_internal {
namespace {

// The low 21 bits of v spread to every third bit.
uint64_t Spread(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::vector<int32_t> SpatialOrder(const std::vector<Vec3>& points) {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool any = false;
  for (const Vec3& p : points) {
    if (!IsFinite(p)) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = any ? std::min(lo[k], p[k]) : p[k];
      hi[k] = any ? std::max(hi[k], p[k]) : p[k];
    }
    any = true;
  }
  constexpr double kCells = 2097151.0;  // 2^21 - 1
  std::vector<uint64_t> key(points.size(), 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!IsFinite(p)) continue;
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double span = hi[k] - lo[k];
      const double t = span > 0.0 ? (p[k] - lo[k]) / span : 0.0;
      code |= Spread(static_cast<uint64_t>(std::clamp(t, 0.0, 1.0) * kCells)) << k;
    }
    key[i] = code + 1;  // 0 is kept for non-finite points
  }
  std::vector<int32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return key[a] < key[b]; });
  return order;
}

}  // namespace sp::visibility_internal
