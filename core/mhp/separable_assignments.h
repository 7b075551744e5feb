// Internal to core/mhp: the separable assignments of normals on one great circle (docs/MHP.md,
// "On-circle normals"). A line through the origin in the circle's plane that puts the normals on
// its positive side on side 1 (the at most two on the line go either way) gives a separable
// assignment; there are O(k) of them, and they are the vertices of the zonotope of the normals'
// weighted vectors, which is why the bounds of the on-circle search maximise over them.
#ifndef SETUP_PLANNER_CORE_MHP_SEPARABLE_ASSIGNMENTS_H_
#define SETUP_PLANNER_CORE_MHP_SEPARABLE_ASSIGNMENTS_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/vec3.h"
#include "core/mhp/circle_order.h"

namespace sp::mhp_internal {

// One assignment of a set of on-circle units (positions into the circle's units).
struct Separable {
  Vec3 s1;          // sum of the weighted normals put on side 1
  size_t line;      // unit on the line (SIZE_MAX: n <= 3, `ties` is the whole mask)
  int open_side;    // +1: left of the line on side 1, -1: right
  uint32_t ties;    // bit 0: unit `line` on side 1, bit 1: its antipode on side 1
  size_t antipode;  // position of the antipode of `line`, or SIZE_MAX
};

class SeparableAssignments {
 public:
  // The separable assignments of the units `set` (distinct positions < order.size(); weighted[p]
  // is unit p's weighted normal): all 2^n for n <= 3 (each is separable for n <= 2 anyway), else
  // for each unit i, the open half-plane left or right of the line through i with every choice
  // for the units on that line (i and its antipode, if present); O(n) in all, by prefix sums
  // over the angular order. May repeat an assignment. `total` = the sum over `set`, in set order.
  void Enumerate(const CircleOrder& order, const std::vector<Vec3>& weighted, const std::vector<size_t>& set,
                 std::vector<Separable>* out, Vec3* total);

  // Side-1 flags over `set` (aligned with it) of a candidate from Enumerate(order, ., set).
  static void FlagsOf(const CircleOrder& order, const std::vector<size_t>& set, const Separable& c,
                      std::vector<uint8_t>* flags);

 private:
  std::vector<uint8_t> in_set_;
  std::vector<size_t> sorted_;
  std::vector<Vec3> prefix_;
};

}  // namespace sp::mhp_internal

#endif  // SETUP_PLANNER_CORE_MHP_SEPARABLE_ASSIGNMENTS_H_
