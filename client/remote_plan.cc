#include "client/remote_plan.h"

#include <chrono>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "api/plan_convert.h"
#include "api/status_convert.h"
#include "core/common/status_macros.h"
#include "core/mesh/mesh_reader.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "setupplanner/v1/setup_planner.grpc.pb.h"

namespace sp::cli {
namespace {

namespace v1 = ::setupplanner::v1;

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address) {
  grpc::ChannelArguments args;
  // gRPC's 4 MiB default would refuse big meshes and big per-face results; the server enforces
  // its own limits and says so.
  args.SetMaxReceiveMessageSize(-1);
  args.SetMaxSendMessageSize(-1);
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
}

void SetTimeout(grpc::ClientContext& context, double timeout_seconds) {
  if (timeout_seconds > 0.0) {
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::duration_cast<std::chrono::system_clock::duration>(
                             std::chrono::duration<double>(timeout_seconds)));
  }
}

absl::Status WithAddress(const std::string& address, absl::Status status) {
  if (status.code() == absl::StatusCode::kUnavailable) {
    return absl::UnavailableError(absl::StrCat(address, ": ", status.message()));
  }
  return status;
}

}  // namespace

absl::StatusOr<SetupPlan> PlanViaServer(const std::string& address, const std::string& mesh_path,
                                        const PartLoadOptions& load, const PlanOptions& options, Progress* progress,
                                        double timeout_seconds) {
  SP_ASSIGN_OR_RETURN(MeshFormat format, MeshFormatFromPath(mesh_path));
  SP_ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(mesh_path));
  v1::PlanRequest request;
  v1::MeshFile* file = request.mutable_mesh()->mutable_file();
  file->set_format(api::MeshFormatToProto(format));
  file->set_data(std::move(bytes));
  file->set_name(mesh_path);
  api::LoadOptionsToProto(load.mesh, request.mutable_load());
  api::StepOptionsToProto(load.step, request.mutable_load());
  api::PlanOptionsToProto(options, request.mutable_tool(), request.mutable_options());

  auto stub = v1::SetupPlanner::NewStub(MakeChannel(address));
  grpc::ClientContext context;
  SetTimeout(context, timeout_seconds);
  std::unique_ptr<grpc::ClientReader<v1::PlanEvent>> reader = stub->StreamPlan(&context, request);
  v1::PlanEvent event;
  bool have_result = false;
  v1::PlanResponse result;
  while (reader->Read(&event)) {
    if (have_result) {
      context.TryCancel();
      reader->Finish();
      return absl::InternalError(absl::StrCat(address, ": the server sent an event after the result"));
    }
    if (event.has_progress()) {
      if (progress != nullptr) progress->Report(event.progress().stage(), event.progress().fraction());
    } else if (event.has_result()) {
      result = std::move(*event.mutable_result());
      have_result = true;
    }
  }
  SP_RETURN_IF_ERROR(WithAddress(address, api::FromGrpcStatus(reader->Finish())));
  if (!have_result) {
    return absl::InternalError(absl::StrCat(address, ": the stream ended without a result"));
  }
  return api::SetupPlanFromProto(result.plan());
}

absl::StatusOr<std::string> QueryHealth(const std::string& address, const std::string& service,
                                        double timeout_seconds) {
  auto stub = grpc::health::v1::Health::NewStub(MakeChannel(address));
  grpc::ClientContext context;
  SetTimeout(context, timeout_seconds);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  SP_RETURN_IF_ERROR(WithAddress(address, api::FromGrpcStatus(stub->Check(&context, request, &response))));
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
}

}  // namespace sp::cli
