// What setupplanner.v1.SetupPlanner is configured with: the planning it runs (PlannerBackend,
// injected so the service mechanics are tested with scripted backends in tests/server and bound
// to the real pipeline by server/production_backend.h) and its limits (ServiceOptions).
#ifndef SETUP_PLANNER_SERVER_SERVICE_OPTIONS_H_
#define SETUP_PLANNER_SERVER_SERVICE_OPTIONS_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/cad/cad_part.h"
#include "core/cad/step_subprocess.h"
#include "core/common/progress.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/plan/setup_plan.h"
#include "setupplanner/v1/setup_planner.pb.h"

namespace sp::server {

// What the service runs on its workers. Every function may be called from several workers at once.
struct PlannerBackend {
  // ValidatePlanOptions: InvalidArgument naming the option.
  std::function<absl::Status(const PlanOptions&, const LoadedMesh&)> validate;
  // PlanSetups: must poll `stop` and return its status when it trips; `progress` may be null.
  std::function<absl::StatusOr<SetupPlan>(const LoadedMesh&, const PlanOptions&, const StopToken&, Progress*)> plan;
  // The HTML page of a plan for PlanRequest.html_page, as app::PlanPage (null: such requests are
  // UNIMPLEMENTED). `title` names the mesh (the client's file name, or "mesh").
  std::function<absl::StatusOr<std::string>(const LoadedMesh&, const PartSource&, const SetupPlan&, const PlanOptions&,
                                            const std::string& title)>
      render_page;
  // The bare MHP solver with its proto conversion (null: SolveMhp is UNIMPLEMENTED).
  std::function<absl::Status(const setupplanner::v1::MhpRequest&, const StopToken&, setupplanner::v1::MhpResponse*)>
      solve_mhp;
};

struct ServiceOptions {
  // Calls admitted at once (running, waiting for a worker, or uploading); one more is
  // RESOURCE_EXHAUSTED.
  int max_concurrent = 8;
  // Calls admitted at once for one identified client (a token's name or a client certificate's
  // subject, server/client_limits.h); 0 = half of max_concurrent, rounded up. Anonymous calls
  // share max_concurrent only.
  int max_concurrent_per_client = 0;
  // File of hashed bearer tokens and their rights (server/token_auth.h); empty: no token needed.
  std::string auth_tokens_file;
  // Refuse this service's calls on plaintext connections (set by RunningServer when TLS is on, so
  // the plaintext --probe-listen port serves health and reflection only).
  bool require_tls = false;
  // Largest mesh accepted, in faces; 0 = no limit.
  int64_t max_faces = 5'000'000;
  // Largest mesh one UploadPlan call may stream, in bytes (checked against the header before
  // anything is buffered).
  int64_t max_upload_bytes = int64_t{1} << 30;
  // Worker threads; 0 = one per hardware thread.
  int worker_threads = 0;
  // Receives one line per request; null writes it to stderr.
  std::function<void(const std::string&)> log;
  // STEP files are read in a child process with these limits (core/cad/step_subprocess.h).
  StepWorkerLimits step_worker;
};

// max_concurrent_per_client with its default resolved.
inline int PerClientLimit(const ServiceOptions& options) {
  return options.max_concurrent_per_client > 0 ? options.max_concurrent_per_client : (options.max_concurrent + 1) / 2;
}

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_SERVICE_OPTIONS_H_
