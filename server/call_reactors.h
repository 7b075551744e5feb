// The reactors of setupplanner.v1.SetupPlanner on gRPC's callback API, and what every call shares
// (CallShared: authentication and admission under the limits, the worker pool, the backend, the
// log). Each
// reactor admits its call on the gRPC thread, computes on a worker (server/plan_request.h for
// plans), carries the deadline and cancellation into a sp::StopToken, converts the final status
// once (api/status_convert.h), writes one log line and finishes exactly once.
#ifndef SETUP_PLANNER_SERVER_CALL_REACTORS_H_
#define SETUP_PLANNER_SERVER_CALL_REACTORS_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "core/common/stop_token.h"
#include "grpcpp/grpcpp.h"
#include "server/client_limits.h"
#include "server/service_options.h"
#include "server/token_auth.h"
#include "server/worker_pool.h"
#include "setupplanner/v1/setup_planner.pb.h"

namespace sp::server {

// What each request contributes to its log line.
struct RequestRecord {
  const char* method = "";
  std::string peer;
  // Who the call is, as the log and the per-client limit name it: "token:NAME" or "cert:SUBJECT",
  // "" for an anonymous call. Never the token itself.
  std::string client;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  int64_t request_bytes = -1;
  int64_t faces = -1;
  // For a stopped call (deadline or cancel): how long its worker went on after the stop, in ms;
  // -1 when the call was not stopped while it held a worker.
  double stop_to_free_ms = -1.0;
};

class CallShared {
 public:
  // `backend.plan` and `backend.validate` must be set; options as RunningServer checks them
  // (server/server_runner.h, ValidateServerConfig).
  CallShared(PlannerBackend backend, ServiceOptions options);

  // Admission of one call of `record->method`: on a TLS connection when TLS is required, with a
  // token that may call the method when tokens are required (server/token_auth.h), and under the
  // server's and the client's limits (server/client_limits.h). Sets record->client. OK, or
  // UNAUTHENTICATED / PERMISSION_DENIED / RESOURCE_EXHAUSTED saying why. Every OK is paired with
  // exactly one Release of the same record.
  absl::Status Admit(const grpc::CallbackServerContext& context, RequestRecord* record);
  void Release(const RequestRecord& record);
  int admitted() const { return limits_.admitted(); }

  void Submit(std::function<void()> task) { pool_->Submit(std::move(task)); }
  // Runs what is still queued and joins the workers (see PlannerService::JoinWorkers).
  void JoinWorkers() { pool_.reset(); }

  const PlannerBackend& backend() const { return backend_; }
  const ServiceOptions& options() const { return options_; }
  void Log(const RequestRecord& record, const absl::Status& status) const;

 private:
  void Emit(const std::string& line) const;

  PlannerBackend backend_;
  ServiceOptions options_;
  ClientLimits limits_;
  std::unique_ptr<TokenFile> tokens_;  // null: no token needed
  std::unique_ptr<WorkerPool> pool_;
};

// Unary calls (Plan, SolveMhp): `work` runs on a worker and fills the call's response.
using UnaryWork = std::function<absl::Status(const StopToken&, RequestRecord*)>;
grpc::ServerUnaryReactor* NewUnaryReactor(CallShared* shared, grpc::CallbackServerContext* context, const char* method,
                                          UnaryWork work);
// StreamPlan: progress events, then the result.
grpc::ServerWriteReactor<setupplanner::v1::PlanEvent>* NewStreamPlanReactor(
    CallShared* shared, grpc::CallbackServerContext* context, const setupplanner::v1::PlanRequest* request);
// UploadPlan: reads the header and the chunks (server/upload_assembly.h), then answers as
// StreamPlan does.
grpc::ServerBidiReactor<setupplanner::v1::UploadRequest, setupplanner::v1::PlanEvent>* NewUploadPlanReactor(
    CallShared* shared, grpc::CallbackServerContext* context);

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_CALL_REACTORS_H_
