// File readers for STL (ASCII and binary), OBJ, PLY (ASCII, binary little/big endian) and OFF.
// STEP and 3MF are named here so every caller picks formats by one extension table, but they are
// read by core/cad (load_part.h): ParsePolygonSoup refuses them.
// They return the polygons exactly as listed (no welding, no triangulation); build_mesh.h turns
// them into a TriangleMesh. Errors are absl::InvalidArgumentError (NotFoundError for a missing
// file) whose message starts with the source name and says the line, element or index at fault.
#ifndef SETUP_PLANNER_CORE_MESH_MESH_READER_H_
#define SETUP_PLANNER_CORE_MESH_MESH_READER_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/common/stop_token.h"
#include "core/mesh/polygon_soup.h"

namespace sp {

enum class MeshFormat { kStl, kObj, kPly, kOff, kStep, k3mf };

// Lower-case name: "stl", "obj", "ply", "off", "step", "3mf".
const char* MeshFormatName(MeshFormat format);
// Format from a file name's extension (case-insensitive; .stp and .step are STEP); InvalidArgument
// names the file.
absl::StatusOr<MeshFormat> MeshFormatFromPath(const std::string& path);
// Format from a name such as "stl", "STL", "step", "stp" or "3mf"; InvalidArgument otherwise.
absl::StatusOr<MeshFormat> MeshFormatFromName(absl::string_view name);

struct ReadLimits {
  // Largest number of polygons (and of points) accepted; protects memory on hostile headers.
  int64_t max_elements = 50'000'000;
};

// True for the formats core/cad reads (STEP, 3MF).
bool IsCadFormat(MeshFormat format);

// Parses `bytes` in a mesh format (not STEP or 3MF: InvalidArgument). `source_name` (a path, or e.g.
// "request.mesh_file") prefixes every error message. Polls `stop` every 65,536 lines or elements and
// returns its Cancelled / DeadlineExceeded status once it fires.
absl::StatusOr<PolygonSoup> ParsePolygonSoup(absl::string_view bytes, MeshFormat format, const std::string& source_name,
                                             const ReadLimits& limits = {}, const StopToken& stop = StopToken());

// Reads a whole file. NotFound when it does not exist, InvalidArgument when unreadable.
absl::StatusOr<std::string> ReadFileBytes(const std::string& path);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_MESH_READER_H_
