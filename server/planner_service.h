// The gRPC surface of setupplanner.v1.SetupPlanner: one method per RPC, each handing its call to a
// reactor (server/call_reactors.h: admission, the worker pool, deadlines and cancellation, progress
// streaming, status conversion, one log line per request), which plans one request with
// server/plan_request.h. The planning itself is injected as a PlannerBackend
// (server/service_options.h).
#ifndef SETUP_PLANNER_SERVER_PLANNER_SERVICE_H_
#define SETUP_PLANNER_SERVER_PLANNER_SERVICE_H_

#include "server/call_reactors.h"
#include "server/service_options.h"
#include "setupplanner/v1/setup_planner.grpc.pb.h"

namespace sp::server {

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
  grpc::ServerBidiReactor<setupplanner::v1::UploadRequest, setupplanner::v1::PlanEvent>* UploadPlan(
      grpc::CallbackServerContext* context) override;
  grpc::ServerUnaryReactor* SolveMhp(grpc::CallbackServerContext* context, const setupplanner::v1::MhpRequest* request,
                                     setupplanner::v1::MhpResponse* response) override;

  const ServiceOptions& options() const { return shared_.options(); }
  // Calls currently admitted (for tests).
  int admitted() const { return shared_.admitted(); }

  // Runs what is still queued and joins the workers. Call after grpc::Server::Wait() and before
  // the server is destroyed: a worker may still be inside a reactor's Finish() when Wait()
  // returns (ThreadSanitizer caught that race with the server's deletion).
  void JoinWorkers() { shared_.JoinWorkers(); }

 private:
  CallShared shared_;
};

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_PLANNER_SERVICE_H_
