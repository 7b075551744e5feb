// The client side of the gRPC service (proto/setupplanner/v1/setup_planner.proto): runs a plan on
// a setup-planner-server and hands back the same core SetupPlan the in-process PlanSetups would
// return (the conversion is api/plan_convert.h, shared with the server), so `setup-planner
// plan --server` prints and writes exactly what the local run does. Also the health query of
// `setup-planner health`.
#ifndef SETUP_PLANNER_CLIENT_GRPC_REMOTE_H_
#define SETUP_PLANNER_CLIENT_GRPC_REMOTE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/server_connection.h"
#include "core/cad/cad_face_results.h"
#include "core/cad/load_part.h"
#include "core/common/progress.h"
#include "core/plan/setup_plan.h"

namespace sp::cli::grpc_remote {

// Streams the bytes of `mesh_path` (format from its extension) with UploadPlan to `server` in 1 MiB
// chunks, with its size and SHA-256, and converts the result back. The mesh is
// never parsed here: the server reads it. `load` travels as weld tolerance and orientation repair;
// the server applies its own size limits. `progress` (may be null) receives the server's progress
// events in order. `timeout_seconds` > 0 sets the call's deadline, which covers reading the file,
// the upload and the plan (the server stops the plan when it expires); <= 0 waits without one.
// Errors: NotFound / InvalidArgument for the local file, and for a TLS or token file that cannot
// be read; otherwise the server's status with its code and message (InvalidArgument naming the
// field, ResourceExhausted when the server or this client is at its limit or the mesh is over its
// limits, DeadlineExceeded, Unavailable when nothing answers at the address or the TLS handshake
// fails, Unauthenticated without a valid token, PermissionDenied when the token may not plan).
// For a STEP file the server also returns its results per B-rep face: `cad_faces` and
// `triangle_cad_face` (when not null) receive them (empty for mesh files).
absl::StatusOr<SetupPlan> PlanViaServer(const ServerConnection& server, const std::string& mesh_path,
                                        const PartLoadOptions& load, const PlanOptions& options, Progress* progress,
                                        double timeout_seconds, std::vector<CadFaceResult>* cad_faces = nullptr,
                                        PartSource* source = nullptr);

// The serving status the standard grpc.health.v1 service reports for `service` ("" = the whole
// server): "SERVING", "NOT_SERVING", "UNKNOWN"; or the call's error (Unavailable, NotFound for an
// unknown service, DeadlineExceeded).
absl::StatusOr<std::string> QueryHealth(const ServerConnection& server, const std::string& service,
                                        double timeout_seconds);

}  // namespace sp::cli::grpc_remote

#endif  // SETUP_PLANNER_CLIENT_GRPC_REMOTE_H_
