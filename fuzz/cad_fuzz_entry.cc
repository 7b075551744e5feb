#include <string>

#include "core/cad/load_part.h"
#include "core/common/status_macros.h"
#include "fuzz/fuzz_entry_points.h"

namespace sp::fuzz {
namespace {

void FuzzPart(MeshFormat format, const uint8_t* data, size_t size) {
  const absl::string_view bytes(reinterpret_cast<const char*>(data), size);
  PartLoadOptions options;
  // Bounds the tessellation of a mutated file whose tiny features would ask for millions of
  // triangles at the default deflection.
  options.mesh.limits.max_elements = 2'000'000;
  // STEP goes through the child process, as on the server: OpenCASCADE 7.6.3 itself crashes on
  // some files (tests/data/fuzz/step/regression-occt-segv-*), which must end as a status.
  options.step_worker.seconds = 20;  // under libFuzzer's -timeout=25
  absl::StatusOr<LoadedPart> part = LoadPartBytes(bytes, format, "fuzz", options);
  if (!part.ok()) {
    // Every OpenCASCADE / lib3mf failure is a status naming the source, never an escape.
    SP_CHECK(part.status().code() == absl::StatusCode::kInvalidArgument ||
             part.status().code() == absl::StatusCode::kResourceExhausted);
    SP_CHECK(std::string(part.status().message()).rfind("fuzz", 0) == 0);
    // A worker that exits with an error code (a sanitizer's leak report, a bad reply) is a bug of
    // ours, unlike a crash inside OpenCASCADE, which ends the child by a signal.
    SP_CHECK(std::string(part.status().message()).find("the STEP worker failed") == std::string::npos);
    return;
  }
  const TriangleMesh& mesh = part->loaded.mesh;
  const int64_t nv = static_cast<int64_t>(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) SP_CHECK(IsFinite(v));
  for (const Face& f : mesh.faces) {
    for (int c = 0; c < 3; ++c) SP_CHECK(f[c] >= 0 && f[c] < nv);
  }
  const PartSource& s = part->source;
  if (format == MeshFormat::kStep) {
    SP_CHECK(s.triangle_face.size() == mesh.faces.size());
    for (int32_t f : s.triangle_face) SP_CHECK(f >= 0 && f < s.face_count);
    SP_CHECK(s.deflection > 0);
  } else {
    SP_CHECK(s.triangle_face.empty());
  }
}

}  // namespace

void FuzzStepFile(const uint8_t* data, size_t size) { FuzzPart(MeshFormat::kStep, data, size); }
void Fuzz3mfFile(const uint8_t* data, size_t size) { FuzzPart(MeshFormat::k3mf, data, size); }

}  // namespace sp::fuzz
