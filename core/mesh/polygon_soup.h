// What a file reader produces before welding: points and polygons exactly as the file lists them.
#ifndef SETUP_PLANNER_CORE_MESH_POLYGON_SOUP_H_
#define SETUP_PLANNER_CORE_MESH_POLYGON_SOUP_H_

#include <cstdint>
#include <vector>

#include "core/common/vec3.h"

namespace sp {

struct PolygonSoup {
  std::vector<Vec3> points;
  // Polygon k has indices polygon_indices[polygon_offsets[k] .. polygon_offsets[k+1]).
  std::vector<int32_t> polygon_indices;
  std::vector<int64_t> polygon_offsets{0};

  int64_t polygon_count() const { return static_cast<int64_t>(polygon_offsets.size()) - 1; }
  void AddPolygon(const int32_t* begin, const int32_t* end) {
    polygon_indices.insert(polygon_indices.end(), begin, end);
    polygon_offsets.push_back(static_cast<int64_t>(polygon_indices.size()));
  }
};

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_POLYGON_SOUP_H_
