// Writers for the formats the readers accept, so parts can be generated, converted and
// round-tripped in tests. Face order is preserved.
#ifndef SETUP_PLANNER_CORE_MESH_MESH_WRITER_H_
#define SETUP_PLANNER_CORE_MESH_MESH_WRITER_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/mesh/mesh_reader.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

enum class StlEncoding { kBinary, kAscii };
enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

// Serialises `mesh`; `face_colors`, when not empty (#F RGB), is written as PLY face properties
// red/green/blue (ignored by the other formats).
std::string SerializeStl(const TriangleMesh& mesh, StlEncoding encoding);
std::string SerializeObj(const TriangleMesh& mesh);
std::string SerializeOff(const TriangleMesh& mesh);
std::string SerializePly(const TriangleMesh& mesh, PlyEncoding encoding,
                         const std::vector<std::array<uint8_t, 3>>& face_colors = {});

// Writes `bytes` to `path`, atomically (temporary file + rename) so a failure never leaves a
// half-written file. InvalidArgument naming the path on failure.
absl::Status WriteFileBytes(const std::string& path, const std::string& bytes);

// Chooses the format by the path's extension (binary STL, binary little-endian PLY).
absl::Status WriteMeshFile(const std::string& path, const TriangleMesh& mesh);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_MESH_WRITER_H_
