#include <cmath>
#include <cstring>
#include <string>

#include "core/common/status_macros.h"
#include "core/mesh/load_mesh.h"
#include "fuzz/fuzz_entry_points.h"

namespace sp::fuzz {
namespace {

// What every later stage assumes of a loaded mesh.
void CheckLoaded(const LoadedMesh& loaded) {
  const TriangleMesh& mesh = loaded.mesh;
  const int64_t nv = static_cast<int64_t>(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) SP_CHECK(IsFinite(v));
  for (const Face& f : mesh.faces) {
    for (int c = 0; c < 3; ++c) SP_CHECK(f[c] >= 0 && f[c] < nv);
  }
  SP_CHECK(loaded.report.face_count == static_cast<int64_t>(mesh.faces.size()));
  SP_CHECK(loaded.report.vertex_count == nv);
  for (int32_t f : loaded.report.degenerate_faces) {
    SP_CHECK(f >= 0 && f < static_cast<int64_t>(mesh.faces.size()));
  }
  for (int32_t f : loaded.report.duplicate_faces) {
    SP_CHECK(f >= 0 && f < static_cast<int64_t>(mesh.faces.size()));
  }
  SP_CHECK(loaded.report.boundary_edges >= 0 && loaded.report.non_manifold_edges >= 0);
}

}  // namespace

void FuzzMeshFile(MeshFormat format, const uint8_t* data, size_t size) {
  const absl::string_view bytes(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<LoadedMesh> loaded = LoadMeshBytes(bytes, format, "fuzz");
  if (!loaded.ok()) {
    // Every rejection names its source and says something.
    SP_CHECK(loaded.status().code() == absl::StatusCode::kInvalidArgument);
    SP_CHECK(std::string(loaded.status().message()).rfind("fuzz", 0) == 0);
    return;
  }
  CheckLoaded(*loaded);
}

void FuzzBinaryStlBody(const uint8_t* data, size_t size) {
  const uint32_t count = static_cast<uint32_t>(size / 50);
  std::string file(80, '\0');
  file.append(reinterpret_cast<const char*>(&count), 4);
  file.append(reinterpret_cast<const char*>(data), static_cast<size_t>(count) * 50);
  FuzzMeshFile(MeshFormat::kStl, reinterpret_cast<const uint8_t*>(file.data()), file.size());
}

}  // namespace sp::fuzz
