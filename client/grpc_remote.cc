#include "client/grpc_remote.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <utility>

#include "absl/strings/ascii.h"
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

void SetTimeout(grpc::ClientContext& context, double timeout_seconds) {
  if (timeout_seconds > 0.0) {
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::duration_cast<std::chrono::system_clock::duration>(
                             std::chrono::duration<double>(timeout_seconds)));
  }
}

// The whole of a small file (a PEM file, a token file); NotFound naming the flag and the file.
absl::StatusOr<std::string> ReadSmallFile(const char* flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) return absl::NotFoundError(absl::StrCat(flag, ": cannot read ", path));
  return text.str();
}

absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> CredentialsFor(const ServerConnection& server) {
  if (!server.tls()) return grpc::InsecureChannelCredentials();
  if (server.tls_cert_file.empty() != server.tls_key_file.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together");
  }
  // grpcpp/security/credentials.h: empty root certificates mean the system's CA bundle.
  grpc::SslCredentialsOptions options;
  if (!server.tls_ca_file.empty()) {
    SP_ASSIGN_OR_RETURN(options.pem_root_certs, ReadSmallFile("--tls-ca", server.tls_ca_file));
  }
  if (!server.tls_cert_file.empty()) {
    SP_ASSIGN_OR_RETURN(options.pem_cert_chain, ReadSmallFile("--tls-cert", server.tls_cert_file));
    SP_ASSIGN_OR_RETURN(options.pem_private_key, ReadSmallFile("--tls-key", server.tls_key_file));
  }
  return grpc::SslCredentials(options);
}

// The token from the first line of the token file, as the value of the `authorization` metadata.
absl::StatusOr<std::string> AuthorizationOf(const std::string& token_file) {
  SP_ASSIGN_OR_RETURN(const std::string text, ReadSmallFile("--token-file", token_file));
  const std::string token(absl::StripAsciiWhitespace(text.substr(0, text.find('\n'))));
  // Metadata values are printable ASCII (gRPC refuses the call otherwise, with a less clear
  // message); a token never contains a space.
  const bool printable = std::all_of(token.begin(), token.end(), [](char c) { return c > ' ' && c < 127; });
  if (token.empty() || !printable) {
    return absl::InvalidArgumentError(absl::StrCat("--token-file: the first line of ", token_file,
                                                   " must be the token (printable ASCII, no spaces)"));
  }
  return absl::StrCat("Bearer ", token);
}

// A channel and a context for one call to `server`: its credentials, its token and its deadline.
struct Call {
  std::shared_ptr<grpc::Channel> channel;
  grpc::ClientContext context;
};

absl::Status Prepare(const ServerConnection& server, double timeout_seconds, Call* call) {
  SP_ASSIGN_OR_RETURN(std::shared_ptr<grpc::ChannelCredentials> credentials, CredentialsFor(server));
  if (!server.token_file.empty()) {
    SP_ASSIGN_OR_RETURN(const std::string authorization, AuthorizationOf(server.token_file));
    call->context.AddMetadata("authorization", authorization);
  }
  grpc::ChannelArguments args;
  // gRPC's 4 MiB default would refuse big meshes and big per-face results; the server enforces
  // its own limits and says so.
  args.SetMaxReceiveMessageSize(-1);
  args.SetMaxSendMessageSize(-1);
  call->channel = grpc::CreateCustomChannel(server.address, credentials, args);
  SetTimeout(call->context, timeout_seconds);
  return absl::OkStatus();
}

absl::Status WithAddress(const std::string& address, absl::Status status) {
  if (status.code() == absl::StatusCode::kUnavailable) {
    return absl::UnavailableError(absl::StrCat(address, ": ", status.message()));
  }
  return status;
}

}  // namespace

absl::StatusOr<SetupPlan> PlanViaServer(const ServerConnection& server, const std::string& mesh_path,
                                        const PartLoadOptions& load, const PlanOptions& options, Progress* progress,
                                        double timeout_seconds, std::vector<CadFaceResult>* cad_faces,
                                        PartSource* source) {
  // The deadline starts before the file is read, so --timeout covers everything the client does:
  // the digest, the upload and the wait for the plan.
  Call call;
  SP_RETURN_IF_ERROR(Prepare(server, timeout_seconds, &call));
  grpc::ClientContext& context = call.context;
  const std::string& address = server.address;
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

  auto stub = v1::SetupPlanner::NewStub(call.channel);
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

absl::StatusOr<std::string> QueryHealth(const ServerConnection& server, const std::string& service,
                                        double timeout_seconds) {
  Call call;
  SP_RETURN_IF_ERROR(Prepare(server, timeout_seconds, &call));
  auto stub = grpc::health::v1::Health::NewStub(call.channel);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  SP_RETURN_IF_ERROR(WithAddress(server.address, api::FromGrpcStatus(stub->Check(&call.context, request, &response))));
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
}

}  // namespace sp::cli::grpc_remote
