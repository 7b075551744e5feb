// One call from a file (or the bytes of one) to a validated, outward-oriented TriangleMesh.
#ifndef SETUP_PLANNER_CORE_MESH_LOAD_MESH_H_
#define SETUP_PLANNER_CORE_MESH_LOAD_MESH_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/mesh/build_mesh.h"
#include "core/mesh/mesh_reader.h"
#include "core/mesh/mesh_report.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

struct LoadOptions {
  WeldOptions weld;
  OrientOptions orient;
  ReadLimits limits;
};

struct LoadedMesh {
  TriangleMesh mesh;
  MeshReport report;
  int64_t input_points = 0;  // before welding
  int64_t polygons = 0;      // before triangulation
};

// Reads, welds, triangulates and analyses. Errors: NotFound (missing file) or InvalidArgument
// with a message that starts with the file name. Every step polls `stop` (a server's deadline or
// cancel) and returns its Cancelled / DeadlineExceeded status once it fires.
absl::StatusOr<LoadedMesh> LoadMeshFile(const std::string& path, const LoadOptions& options = {},
                                        const StopToken& stop = StopToken());
absl::StatusOr<LoadedMesh> LoadMeshBytes(absl::string_view bytes, MeshFormat format, const std::string& source_name,
                                         const LoadOptions& options = {}, const StopToken& stop = StopToken());
// From a reader's soup (e.g. a tessellated CAD file, core/cad): welds, triangulates, analyses.
absl::StatusOr<LoadedMesh> LoadMeshSoup(const PolygonSoup& soup, const std::string& source_name,
                                        const LoadOptions& options = {}, const StopToken& stop = StopToken());
// From packed arrays (#V*3 coordinates, #F*3 indices), e.g. from a gRPC request.
absl::StatusOr<LoadedMesh> LoadMeshArrays(const std::vector<double>& coordinates, const std::vector<int64_t>& indices,
                                          const std::string& source_name, const LoadOptions& options = {},
                                          const StopToken& stop = StopToken());

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_LOAD_MESH_H_
