// Polygon soup -> indexed triangle mesh: vertex welding and in-order fan triangulation.
#ifndef SETUP_PLANNER_CORE_MESH_BUILD_MESH_H_
#define SETUP_PLANNER_CORE_MESH_BUILD_MESH_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/mesh/polygon_soup.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

struct WeldOptions {
  // Points closer than this fraction of the bounding-box diagonal are merged (greedily, in input
  // order, so the result is deterministic). 0 merges only bit-identical positions (+0 == -0).
  double relative_tolerance = 0.0;
};

struct BuiltMesh {
  TriangleMesh mesh;
  std::vector<int64_t> face_polygon;  // #F: the input polygon each triangle came from
  int64_t input_points = 0;           // points before welding
  int64_t polygons = 0;               // polygons in the input
};

// Welds the points and fan-triangulates each polygon (v0, vk, vk+1) in order, so triangle i is the
// i-th triangle of the input. Vertices keep the order of their first use. InvalidArgument (naming
// `source_name`) when the soup holds no polygon or the tolerance is negative or not finite. Polls
// `stop` after welding and every 65,536 polygons (its Cancelled / DeadlineExceeded status).
absl::StatusOr<BuiltMesh> BuildTriangleMesh(const PolygonSoup& soup, const WeldOptions& options,
                                            const std::string& source_name, const StopToken& stop = StopToken());

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_BUILD_MESH_H_
