// Axis-aligned bounding box: the one definition every module uses for part sizes (relative
// tolerances, default deflections, listings of solids).
#ifndef SETUP_PLANNER_CORE_COMMON_BOUNDING_BOX_H_
#define SETUP_PLANNER_CORE_COMMON_BOUNDING_BOX_H_

#include <algorithm>
#include <limits>
#include <vector>

#include "core/common/vec3.h"

namespace sp {

struct BoundingBox {
  Vec3 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity()};

  bool empty() const { return !(min.x <= max.x && min.y <= max.y && min.z <= max.z); }
  void Add(const Vec3& p) {
    min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
    max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
  }
  // The box of both (boxes of parts of a point set merge into the box of the whole).
  void Add(const BoundingBox& other) {
    if (other.empty()) return;
    Add(other.min);
    Add(other.max);
  }
  // 0 for an empty box.
  double Diagonal() const { return empty() ? 0.0 : Norm(max - min); }
};

inline BoundingBox BoundingBoxOf(const std::vector<Vec3>& points) {
  BoundingBox box;
  for (const Vec3& p : points) box.Add(p);
  return box;
}

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_COMMON_BOUNDING_BOX_H_
