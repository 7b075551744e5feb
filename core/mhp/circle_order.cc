#include "core/mhp/circle_order.h"

#include <algorithm>

#include "core/common/status_macros.h"
#include "core/spherical/exact_predicates.h"

namespace sp::mhp_internal {

void CircleOrder::Build(const std::vector<Vec3>& dirs, const std::vector<int>& units, int pole_a, int pole_b) {
  const size_t k = units.size();
  size_ = k;
  orient_.assign(k * k, 0);
  order_.clear();
  if (k < 4) return;
  SP_CHECK(pole_b >= 0);
  for (size_t x = 0; x < k; ++x) {
    for (size_t y = x + 1; y < k; ++y) {
      const int o = CrossDotSign(dirs[units[x]], dirs[units[y]], dirs[pole_a], dirs[pole_b]);
      orient_[x * k + y] = static_cast<int8_t>(o);
      orient_[y * k + x] = static_cast<int8_t>(-o);
    }
  }
  // Half-planes relative to unit 0, then orientation within each.
  cls_.resize(k);
  for (size_t y = 0; y < k; ++y) {
    const int o = orient_[y];                              // row of unit 0
    cls_[y] = y == 0 ? 0 : (o > 0 ? 1 : (o < 0 ? 3 : 2));  // 2: the antipode of unit 0
  }
  for (size_t y = 0; y < k; ++y) order_.push_back(y);
  std::sort(order_.begin(), order_.end(), [&](size_t x, size_t y) {
    if (cls_[x] != cls_[y]) return cls_[x] < cls_[y];
    return orient_[x * k + y] > 0;  // same open half-plane: counter-clockwise first
  });
}

}  // namespace sp::mhp_internal
