// setupplanner.v1.SetupPlanner on gRPC's callback API: admission (concurrency limit), the worker
// pool, deadlines and cancellation (through sp::StopToken), progress streaming, status conversion
// and one log line per request. The planning itself is injected as a PlannerBackend, so these
// mechanics are tested with scripted backends (tests/server) and bound to the real pipeline
// (core/plan/plan_setups.h, core/mhp) by server/production_backend.h.
#ifndef SETUP_PLANNER_SERVER_PLANNER_SERVICE_H_
#define SETUP_PLANNER_SERVER_PLANNER_SERVICE_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/cad/step_subprocess.h"
#include "core/common/progress.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/plan/setup_plan.h"
#include "server/worker_pool.h"
#include "setupplanner/v1/setup_planner.grpc.pb.h"

namespace sp::server {

// What the service runs on its workers. Every function may be called from several workers at once.
struct PlannerBackend {
  // ValidatePlanOptions: InvalidArgument naming the option.
  std::function<absl::Status(const PlanOptions&, const LoadedMesh&)> validate;
  // PlanSetups: must poll `stop` and return its status when it trips; `progress` may be null.
  std::function<absl::StatusOr<SetupPlan>(const LoadedMesh&, const PlanOptions&, const StopToken&, Progress*)> plan;
  // The HTML page of a plan for PlanRequest.html_page (null: such requests are UNIMPLEMENTED).
  // `title` names the mesh (the client's file name, or "mesh").
  std::function<absl::StatusOr<std::string>(const LoadedMesh&, const SetupPlan&, const PlanOptions&,
                                            const std::string& title)>
      render_page;
  // The bare MHP solver with its proto conversion (null: SolveMhp is UNIMPLEMENTED).
  std::function<absl::Status(const setupplanner::v1::MhpRequest&, const StopToken&, setupplanner::v1::MhpResponse*)>
      solve_mhp;
};

struct ServiceOptions {
  // Calls admitted at once (running or waiting for a worker); one more is RESOURCE_EXHAUSTED.
  int max_concurrent = 8;
  // Largest mesh accepted, in faces; 0 = no limit.
  int64_t max_faces = 5'000'000;
  // Largest mesh one UploadPlan call may stream, in bytes (checked against the header before
  // anything is buffered).
  int64_t max_upload_bytes = int64_t{1} << 30;
  // Worker threads; 0 = one per hardware thread.
  int worker_threads = 0;
  // Receives one line per request; null writes it to stderr.
  std::function<void(const std::string&)> log;
  // STEP files are read in a child process with these limits (core/cad/step_subprocess.h);
  // false reads them in the server's own process (tests only).
  bool step_in_child = true;
  StepWorkerLimits step_worker;
};

class PlannerService final : public setupplanner::v1::SetupPlanner::CallbackService {
 public:
  // `backend.plan` and `backend.validate` must be set.
  PlannerService(PlannerBackend backend, ServiceOptions options);
  // Destroy only after the grpc::Server that serves it has shut down.
  ~PlannerService() override;

  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* context, const setupplanner::v1::PlanRequest* request,
                                 setupplanner::v1::PlanResponse* response) override;
  grpc::ServerWriteReactor<setupplanner::v1::PlanEvent>* StreamPlan(
      grpc::CallbackServerContext* context, const setupplanner::v1::PlanRequest* request) override;
  grpc::ServerUnaryReactor* SolveMhp(grpc::CallbackServerContext* context, const setupplanner::v1::MhpRequest* request,
                                     setupplanner::v1::MhpResponse* response) override;

  const ServiceOptions& options() const { return options_; }
  // Calls currently admitted (for tests and the log).
  int admitted() const { return admitted_.load(); }

  // Runs what is still queued and joins the workers. Call after grpc::Server::Wait() and before
  // the server is destroyed: a worker may still be inside a reactor's Finish() when Wait()
  // returns (ThreadSanitizer caught that race with the server's deletion).
  void JoinWorkers() { pool_.reset(); }

  // Internal to the reactors (planner_service.cc).
  bool TryAdmit();
  void Release();
  WorkerPool& pool() { return *pool_; }
  const PlannerBackend& backend() const { return backend_; }
  void Log(const std::string& line) const;
  // Decodes, validates and plans one request; `faces` receives the mesh's face count once known.
  absl::Status RunPlan(const setupplanner::v1::PlanRequest& request, const StopToken& stop, Progress* progress,
                       setupplanner::v1::PlanResponse* response, int64_t* faces) const;

 private:
  PlannerBackend backend_;
  ServiceOptions options_;
  std::atomic<int> admitted_{0};
  std::unique_ptr<WorkerPool> pool_;
};

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_PLANNER_SERVICE_H_
