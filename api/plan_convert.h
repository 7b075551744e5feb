// The one translation between the API messages (proto/setupplanner/v1/setup_planner.proto) and
// the core value types (core/mesh/load_mesh.h, core/plan/setup_plan.h). The server calls the
// *FromProto side on each request and the *ToProto side on each result; the client
// (client/remote_plan.cc) calls the reverse pair, so a plan that crosses the wire comes back as the
// identical core SetupPlan (doubles travel bit-exactly). No geometry happens here: meshes are only
// handed to the core loader.
#ifndef SETUP_PLANNER_API_PLAN_CONVERT_H_
#define SETUP_PLANNER_API_PLAN_CONVERT_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/cad/cad_face_results.h"
#include "core/cad/load_part.h"
#include "core/mesh/load_mesh.h"
#include "core/mesh/mesh_reader.h"
#include "core/plan/setup_plan.h"
#include "setupplanner/v1/setup_planner.pb.h"

namespace sp::api {

namespace v1 = ::setupplanner::v1;

v1::MeshFormat MeshFormatToProto(MeshFormat format);
// InvalidArgument naming `field` for MESH_FORMAT_UNSPECIFIED or an unknown value.
absl::StatusOr<MeshFormat> MeshFormatFromProto(int format, const char* field);

void LoadOptionsToProto(const LoadOptions& options, v1::LoadOptions* out);
// InvalidArgument naming "load.weld_relative_tolerance" when negative or not finite.
absl::StatusOr<LoadOptions> LoadOptionsFromProto(const v1::LoadOptions& options);

// STEP fields of LoadOptions (step_*). Zero values mean the defaults; out-of-range values are
// InvalidArgument naming "load.step_<field>".
void StepOptionsToProto(const StepOptions& options, v1::LoadOptions* out);
absl::StatusOr<StepOptions> StepOptionsFromProto(const v1::LoadOptions& options);

// Reads the request's mesh (arrays or file bytes, any MeshFormat including STEP and 3MF) with
// `load`. Limits and errors as LoadRequestMesh below; Cancelled / DeadlineExceeded from `stop`.
absl::StatusOr<LoadedPart> LoadRequestPart(const v1::Mesh& mesh, const PartLoadOptions& load, int64_t max_faces,
                                           const StopToken& stop = {},
                                           absl::StatusCode over_limit = absl::StatusCode::kInvalidArgument);
// Reads the request's mesh (arrays or file bytes) with `load`. `max_faces` > 0 bounds the face
// count before anything large is allocated: more is an error of code `over_limit` naming "mesh".
// Other errors are InvalidArgument from the core loader, prefixed with "mesh.arrays" or
// "mesh.file" (or the file name the client gave).
absl::StatusOr<LoadedMesh> LoadRequestMesh(const v1::Mesh& mesh, const LoadOptions& load, int64_t max_faces,
                                           absl::StatusCode over_limit = absl::StatusCode::kInvalidArgument);
// Face count of the request's mesh without parsing it: exact for arrays, -1 for file bytes.
int64_t RequestFaceCount(const v1::Mesh& mesh);

// Proto zero values mean the core defaults where zero is not meaningful (setups 0 = 2, absent
// seed = 1, absent refine = true, UNSPECIFIED enums = the first method), so a client that sets
// nothing gets the CLI's defaults. Range checks stay in ValidatePlanOptions; only enum values the
// core cannot represent are rejected here (InvalidArgument naming "options.<field>").
void PlanOptionsToProto(const PlanOptions& options, v1::Tool* tool, v1::PlanOptions* out);
absl::StatusOr<PlanOptions> PlanOptionsFromProto(const v1::Tool& tool, const v1::PlanOptions& options);

void SetupPlanToProto(const SetupPlan& plan, v1::SetupPlan* out);
// InvalidArgument naming the field when a fixed-size field has the wrong length (e.g.
// "plan.setups[1].rotation has 8 values, expected 9"): a reply from an incompatible server.
absl::StatusOr<SetupPlan> SetupPlanFromProto(const v1::SetupPlan& plan);

void MeshSummaryToProto(const LoadedMesh& mesh, v1::MeshSummary* out);
// The reader's side of the summary: format, unit, solids, B-rep faces, tessellation.
void PartSourceToProto(const PartSource& source, v1::MeshSummary* out);
// The reverse, for a client that let the server read the file: the summary's reader fields and the
// plan's triangle_cad_face. InvalidArgument naming "mesh.topology" for a topology it does not know.
absl::StatusOr<PartSource> PartSourceFromProto(const v1::MeshSummary& summary, const v1::SetupPlan& plan);

// SetupPlan.cad_faces and triangle_cad_face (STEP input only).
void CadFacesToProto(const std::vector<CadFaceResult>& faces, const std::vector<int32_t>& triangle_face,
                     v1::SetupPlan* out);
// InvalidArgument naming the field when a name is not "Face<k>" or the areas do not match the
// plan's setup count.
absl::StatusOr<std::vector<CadFaceResult>> CadFacesFromProto(const v1::SetupPlan& plan);

}  // namespace sp::api

#endif  // SETUP_PLANNER_API_PLAN_CONVERT_H_
