// The reactors of setupplanner.v1.SetupPlanner on gRPC's callback API, and what every call shares
// (CallShared: admission under --max-concurrent, the worker pool, the backend, the log). Each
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
#include "server/service_options.h"
#include "server/worker_pool.h"
#include "setupplanner/v1/setup_planner.pb.h"

namespace sp::server {

// What each request contributes to its log line.
struct RequestRecord {
  const char* method = "";
  std::string peer;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  int64_t request_bytes = -1;
  int64_t faces = -1;
  // For a stopped call (deadline or cancel): how long its worker went on after the stop, in ms;
  // -1 when the call was not stopped while it held a worker.
  double stop_to_free_ms = -1.0;
};

class CallShared {
 public:
  // `backend.plan` and `backend.validate` must be set; options.max_concurrent >= 1.
  CallShared(PlannerBackend backend, ServiceOptions options);

  // Admission: false when max_concurrent calls are already admitted. Every true is paired with
  // exactly one Release.
  bool TryAdmit();
  void Release();
  int admitted() const { return admitted_.load(); }

  void Submit(std::function<void()> task) { pool_->Submit(std::move(task)); }
  // Runs what is still queued and joins the workers (see PlannerService::JoinWorkers).
  void JoinWorkers() { pool_.reset(); }

  const PlannerBackend& backend() const { return backend_; }
  const ServiceOptions& options() const { return options_; }
  void Log(const RequestRecord& record, const absl::Status& status) const;

 private:
  PlannerBackend backend_;
  ServiceOptions options_;
  std::atomic<int> admitted_{0};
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
