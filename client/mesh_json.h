// JSON form of core results for the CLI's --json output.
#ifndef SETUP_PLANNER_CLIENT_MESH_JSON_H_
#define SETUP_PLANNER_CLIENT_MESH_JSON_H_

#include "core/common/vec3.h"
#include "core/mesh/load_mesh.h"
#include "nlohmann/json.hpp"

namespace sp::cli {

inline nlohmann::json ToJson(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }
nlohmann::json MeshReportJson(const LoadedMesh& loaded);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_MESH_JSON_H_
