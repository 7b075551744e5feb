#include "server/planner_service.h"

#include <utility>

#include "server/plan_request.h"

namespace sp::server {

namespace v1 = ::setupplanner::v1;

PlannerService::PlannerService(PlannerBackend backend, ServiceOptions options)
    : shared_(std::move(backend), std::move(options)) {}

PlannerService::~PlannerService() = default;

grpc::ServerUnaryReactor* PlannerService::Plan(grpc::CallbackServerContext* context, const v1::PlanRequest* request,
                                               v1::PlanResponse* response) {
  return NewUnaryReactor(
      &shared_, context, "Plan", [this, request, response](const StopToken& stop, RequestRecord* record) {
        record->request_bytes = static_cast<int64_t>(request->ByteSizeLong());
        const RequestLimits limits = LimitsOf(shared_.options(), absl::StatusCode::kInvalidArgument);
        return PlanRequest(shared_.backend(), limits, *request, stop, nullptr, response, &record->faces);
      });
}

grpc::ServerWriteReactor<v1::PlanEvent>* PlannerService::StreamPlan(grpc::CallbackServerContext* context,
                                                                    const v1::PlanRequest* request) {
  return NewStreamPlanReactor(&shared_, context, request);
}

grpc::ServerBidiReactor<v1::UploadRequest, v1::PlanEvent>* PlannerService::UploadPlan(
    grpc::CallbackServerContext* context) {
  return NewUploadPlanReactor(&shared_, context);
}

grpc::ServerUnaryReactor* PlannerService::SolveMhp(grpc::CallbackServerContext* context, const v1::MhpRequest* request,
                                                   v1::MhpResponse* response) {
  return NewUnaryReactor(&shared_, context, "SolveMhp",
                         [this, request, response](const StopToken& stop, RequestRecord* record) {
                           record->request_bytes = static_cast<int64_t>(request->ByteSizeLong());
                           if (!shared_.backend().solve_mhp) {
                             return absl::UnimplementedError("SolveMhp: this server was built without the solver");
                           }
                           return shared_.backend().solve_mhp(*request, stop, response);
                         });
}

}  // namespace sp::server
