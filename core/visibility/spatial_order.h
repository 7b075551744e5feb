// The order in which core/visibility casts the rays of many points: neighbours first, so that the
// rays of one direction from a block of nearby points traverse the same parts of the scene
// (visibility_map.h, face_access.h). Only the order of the work changes; every answer is written
// back to its point.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_SPATIAL_ORDER_H_
#define SETUP_PLANNER_CORE_VISIBILITY_SPATIAL_ORDER_H_

#include <cstdint>
#include <vector>

#include "core/common/vec3.h"

namespace sp::visibility_internal {

// A permutation of 0..#points-1: the points sorted by the Morton (Z-order) code of their
// coordinates quantised to 2^21 cells per axis of the finite points' bounding box, ties in index
// order. Non-finite points go first. Deterministic; O(#P log #P).
std::vector<int32_t> SpatialOrder(const std::vector<Vec3>& points);

}  // namespace sp::visibility_internal

#endif  // SETUP_PLANNER_CORE_VISIBILITY_SPATIAL_ORDER_H_
