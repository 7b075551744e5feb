// The gRPC client itself: what remote_plan.h promises, with the same contracts, built into the
// plugin setup-planner-remote.so and into tests that talk to an in-process server (they link the
// generated protobuf code already, and one process may register it only once).
#ifndef SETUP_PLANNER_CLIENT_GRPC_REMOTE_H_
#define SETUP_PLANNER_CLIENT_GRPC_REMOTE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/remote_plan.h"
#include "core/cad/cad_face_results.h"
#include "core/cad/load_part.h"
#include "core/common/progress.h"
#include "core/plan/setup_plan.h"

namespace sp::cli::grpc_remote {

// remote_plan.h, PlanViaServer.
absl::StatusOr<SetupPlan> PlanViaServer(const ServerConnection& server, const std::string& mesh_path,
                                        const PartLoadOptions& load, const PlanOptions& options, Progress* progress,
                                        double timeout_seconds, std::vector<CadFaceResult>* cad_faces = nullptr,
                                        PartSource* source = nullptr);

// remote_plan.h, QueryHealth.
absl::StatusOr<std::string> QueryHealth(const ServerConnection& server, const std::string& service,
                                        double timeout_seconds);

}  // namespace sp::cli::grpc_remote

#endif  // SETUP_PLANNER_CLIENT_GRPC_REMOTE_H_
