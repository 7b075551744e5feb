// Internal to core/mhp: the exact cyclic order of the normals on one great circle (docs/MHP.md,
// "On-circle normals"), which the separable assignments and the on-circle search read.
#ifndef SETUP_PLANNER_CORE_MHP_CIRCLE_ORDER_H_
#define SETUP_PLANNER_CORE_MHP_CIRCLE_ORDER_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/vec3.h"

namespace sp::mhp_internal {

class CircleOrder {
 public:
  // `units`: indices into `dirs` of k unit directions on the great circle whose pole is
  // dirs[pole_a] x dirs[pole_b]. For k >= 4 (pole_b >= 0 then, checked) computes every pairwise
  // orientation and the angular order; for k < 4 both stay empty (the callers enumerate all
  // assignments of so few units instead). Buffers are reused across calls.
  void Build(const std::vector<Vec3>& dirs, const std::vector<int>& units, int pole_a, int pole_b);

  size_t size() const { return size_; }
  // Row x of the orientation table: Row(x)[y] = sign of (u_x x u_y) . pole for positions x, y
  // (0 on the diagonal and for antipodes), exact because the pole is dirs[a] x dirs[b]
  // (Binet-Cauchy, no constructed vector). Only for k >= 4.
  const int8_t* Row(size_t x) const { return &orient_[x * size_]; }
  // Every position in counter-clockwise order about the pole, starting at position 0: the open
  // half-plane left of unit 0, then its antipode (if present), then the right half-plane.
  const std::vector<size_t>& order() const { return order_; }

 private:
  size_t size_ = 0;
  std::vector<int8_t> orient_;
  std::vector<size_t> order_;
  std::vector<int> cls_;
};

}  // namespace sp::mhp_internal

#endif  // SETUP_PLANNER_CORE_MHP_CIRCLE_ORDER_H_
