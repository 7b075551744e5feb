#include "client/grpc_remote.h"

#include <chrono>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "api/plan_convert.h"
#include "api/status_convert.h"
#include "client/upload_file.h"
#include "core/common/status_macros.h"
#include "core/mesh/mesh_reader.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "setupplanner/v1/setup_planner.grpc.pb.h"

namespace sp::cli::grpc_remote {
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
                                        double timeout_seconds, std::vector<CadFaceResult>* cad_faces,
                                        PartSource* source) {
  // The deadline starts before the file is read, so --timeout covers everything the client does:
  // the digest, the upload and the wait for the plan.
  grpc::ClientContext context;
  SetTimeout(context, timeout_seconds);
  SP_ASSIGN_OR_RETURN(MeshFormat format, MeshFormatFromPath(mesh_path));
  SP_ASSIGN_OR_RETURN(UploadFile file, UploadFile::Open(mesh_path));

  v1::UploadRequest header_message;
  v1::UploadHeader* header = header_message.mutable_header();
  api::LoadOptionsToProto(load.mesh, header->mutable_request()->mutable_load());
  api::StepOptionsToProto(load.step, header->mutable_request()->mutable_load());
  api::PlanOptionsToProto(options, header->mutable_request()->mutable_tool(),
                          header->mutable_request()->mutable_options());
  header->mutable_file()->set_format(api::MeshFormatToProto(format));
  header->mutable_file()->set_name(mesh_path);
  header->set_total_size(file.size());
  header->set_sha256(file.sha256());

  auto stub = v1::SetupPlanner::NewStub(MakeChannel(address));
  std::unique_ptr<grpc::ClientReaderWriter<v1::UploadRequest, v1::PlanEvent>> stream = stub->UploadPlan(&context);
  // A failed write means the server has already finished the call (an error it names, read by
  // Finish below) or the connection is gone: stop sending either way.
  absl::Status local = absl::OkStatus();
  if (stream->Write(header_message)) {
    v1::UploadRequest chunk_message;
    while (true) {
      absl::StatusOr<bool> more = file.Next(chunk_message.mutable_chunk());
      if (!more.ok()) {
        local = more.status();
        context.TryCancel();
        break;
      }
      if (!*more || !stream->Write(chunk_message)) break;
    }
  }
  stream->WritesDone();
  v1::PlanEvent event;
  bool have_result = false;
  v1::PlanResponse result;
  while (stream->Read(&event)) {
    if (have_result) {
      context.TryCancel();
      stream->Finish();
      return absl::InternalError(absl::StrCat(address, ": the server sent an event after the result"));
    }
    if (event.has_progress()) {
      if (progress != nullptr) progress->Report(event.progress().stage(), event.progress().fraction());
    } else if (event.has_result()) {
      result = std::move(*event.mutable_result());
      have_result = true;
    }
  }
  const absl::Status status = api::FromGrpcStatus(stream->Finish());
  SP_RETURN_IF_ERROR(local);
  SP_RETURN_IF_ERROR(WithAddress(address, status));
  if (!have_result) {
    return absl::InternalError(absl::StrCat(address, ": the stream ended without a result"));
  }
  if (cad_faces != nullptr) {
    SP_ASSIGN_OR_RETURN(*cad_faces, api::CadFacesFromProto(result.plan()));
  }
  if (source != nullptr) {
    SP_ASSIGN_OR_RETURN(*source, api::PartSourceFromProto(result.mesh(), result.plan()));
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

}  // namespace sp::cli::grpc_remote
