// One call from any input file (mesh formats, STEP, 3MF) to a validated, outward-oriented mesh plus
// where its triangles came from (B-rep faces, solids, unit). Mesh formats go to core/mesh; STEP and
// 3MF are read here and finished by the same welding and validation (LoadMeshSoup).
#ifndef SETUP_PLANNER_CORE_CAD_LOAD_PART_H_
#define SETUP_PLANNER_CORE_CAD_LOAD_PART_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cad/cad_part.h"
#include "core/cad/step_reader.h"
#include "core/cad/step_subprocess.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"

namespace sp {

// A STEP reader that runs in the calling process: ReadStep (step_reader.h), whose definition is in
// the library core_cad_step, the one that links OpenCASCADE.
using InProcessStepReader = absl::StatusOr<CadTessellation> (*)(absl::string_view bytes, const std::string& source_name,
                                                                const StepOptions& options, const StopToken& stop);

struct PartLoadOptions {
  LoadOptions mesh;  // welding, orientation repair, size limits (every format)
  StepOptions step;  // tessellation and solid choice (STEP only)
  // STEP is read in a child process with `step_worker`'s limits (step_subprocess.h), so a file
  // that crashes OpenCASCADE costs that process only, and a program that links core_cad never
  // maps OpenCASCADE. A program that links core_cad_step may set &ReadStep here to read in its own
  // process instead (the tests of the reader).
  InProcessStepReader step_in_process = nullptr;
  StepWorkerLimits step_worker;
};

struct LoadedPart {
  LoadedMesh loaded;  // face i = triangle i of the reader's output
  PartSource source;  // source.triangle_face[i] = B-rep face of face i (STEP), else empty
};

// Turns a tessellation into a LoadedPart (weld, validate, orient); the triangle -> face map keeps
// its meaning because welding never reorders faces. InvalidArgument when the map's length does
// not match the triangles (a corrupt worker reply).
absl::StatusOr<LoadedPart> FinishPart(CadTessellation tessellation, const std::string& source_name,
                                      const LoadOptions& options);

// Reads `bytes` in `format`: mesh formats as LoadMeshBytes, STEP with ReadStepInChild (or
// options.step_in_process), 3MF with Read3mf. Errors name `source_name` (see the readers' headers).
absl::StatusOr<LoadedPart> LoadPartBytes(absl::string_view bytes, MeshFormat format, const std::string& source_name,
                                         const PartLoadOptions& options = {}, const StopToken& stop = {});
// The same for a file, its format from the extension. NotFound when it does not exist.
absl::StatusOr<LoadedPart> LoadPartFile(const std::string& path, const PartLoadOptions& options = {},
                                        const StopToken& stop = {});

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_LOAD_PART_H_
