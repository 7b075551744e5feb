// Internal to core/mhp: one great circle of the sweep with its on-circle units (docs/MHP.md,
// "On-circle normals"), and the evaluation of a list of their assignments against the best split
// found so far.
#ifndef SETUP_PLANNER_CORE_MHP_CIRCLE_CANDIDATES_H_
#define SETUP_PLANNER_CORE_MHP_CIRCLE_CANDIDATES_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/common/vec3.h"
#include "core/mhp/circle_order.h"
#include "core/mhp/merged_instance.h"
#include "core/mhp/mhp.h"
#include "core/mhp/separable_assignments.h"
#include "core/spherical/spherical_polygon.h"

namespace sp::mhp_internal {

// The units on the circle whose pole is dirs[pole_a] x dirs[pole_b] (pole_b = -1: all
// directions are parallel and any circle through them is meant), by position.
struct OnCircle {
  int pole_a = -1;
  int pole_b = -1;
  std::vector<int> units;       // unique-direction indices
  std::vector<Vec3> weighted;   // per position: merged.weighted[units[p]]
  std::vector<size_t> all;      // 0 .. #units - 1
  std::vector<size_t> general;  // positions of units with general duals
  std::vector<size_t> hemi;     // positions of units whose dual is their own hemisphere
  CircleOrder order;

  // Fills every field for `units` (buffers reused across circles).
  void Set(const MergedInstance& merged, int a, int b, const std::vector<int>& on_circle);
};

// The side intersection an assignment adds to: side 0 or 1 -> polygon, computed on first use by
// the caller if it likes (most circles are pruned before they need it).
using SideBase = std::function<const SphericalPolygon&(int side)>;

class CandidateEvaluator {
 public:
  CandidateEvaluator(const MergedInstance& merged, Best* best, MhpStats* stats)
      : merged_(merged), best_(best), stats_(stats) {}

  // Evaluates the assignments `candidates` (from SeparableAssignments::Enumerate over `set`) of
  // `circle` on top of the side intersections `base` and the side sums t1_base, t2_base; the
  // units outside `set` are on the sides in `assigned` (per position: 0 side 1, 1 side 2).
  // E of a side is at most |t| (N is a unit vector), so a candidate whose |t1| + |t2| cannot
  // beat the best (Best::Dominates) is skipped; `sorted`: most promising first, so that once the
  // best E reaches the next candidate's bound the rest are pruned at once. The r-th candidate
  // tried has the key `at` with rank at.rank + r. Updates *best and the stats.
  void Evaluate(const OnCircle& circle, const SideBase& base, const Vec3& t1_base, const Vec3& t2_base,
                const std::vector<size_t>& set, const std::vector<Separable>& candidates, bool sorted,
                const std::vector<int>& assigned, const SplitKey& at);

  // |t1| + |t2| of a candidate, with the candidate's index: the order Evaluate and the search's
  // bounds try candidates in.
  struct Scored {
    double bound;
    Vec3 t1;
    Vec3 t2;
    size_t index;
  };

 private:
  const MergedInstance& merged_;
  Best* best_;
  MhpStats* stats_;
  std::vector<Scored> scored_;
  std::vector<uint8_t> flags_;
};

}  // namespace sp::mhp_internal

#endif  // SETUP_PLANNER_CORE_MHP_CIRCLE_CANDIDATES_H_
