#include "server/server_runner.h"

#include <limits>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_builder.h"

namespace sp::server {

absl::Status ValidateServerConfig(const ServerConfig& config) {
  // gRPC takes an int and protobuf cannot parse beyond 2 GiB.
  if (config.max_message_bytes < 1 || config.max_message_bytes > std::numeric_limits<int32_t>::max()) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_message_bytes: ", config.max_message_bytes, " is outside 1 .. 2^31 - 1"));
  }
  if (config.service.max_concurrent < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_concurrent: ", config.service.max_concurrent, " must be at least 1"));
  }
  if (config.service.max_upload_bytes < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_upload_bytes: ", config.service.max_upload_bytes, " must be at least 1"));
  }
  if (config.service.max_faces < 0) {
    return absl::InvalidArgumentError(absl::StrCat("max_faces: ", config.service.max_faces, " must be >= 0"));
  }
  if (config.service.max_concurrent_per_client < 0 ||
      config.service.max_concurrent_per_client > config.service.max_concurrent) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_concurrent_per_client: ", config.service.max_concurrent_per_client, " is outside 0 .. ",
                     "max_concurrent (", config.service.max_concurrent, ")"));
  }
  if (absl::Status tls = CheckTlsFiles(config.tls); !tls.ok()) return tls;
  if (!config.probe_listen.empty()) {
    if (!config.tls.enabled()) {
      return absl::InvalidArgumentError(
          "--probe-listen is for TLS servers: without TLS, probes reach health on --listen itself");
    }
    if (config.probe_listen == config.listen && !absl::EndsWith(config.listen, ":0")) {
      return absl::InvalidArgumentError("--probe-listen must differ from --listen");
    }
  }
  if (!config.service.auth_tokens_file.empty()) {
    absl::StatusOr<TokenTable> tokens = TokenFile::Read(config.service.auth_tokens_file);
    if (!tokens.ok()) return absl::InvalidArgumentError(tokens.status().message());
  }
  return absl::OkStatus();
}

bool IsLoopbackAddress(const std::string& listen) {
  if (absl::StartsWith(listen, "unix:") || absl::StartsWith(listen, "unix-abstract:")) return true;
  if (absl::StartsWith(listen, "[::1]:") || absl::StartsWith(listen, "localhost:")) return true;
  return absl::StartsWith(listen, "127.");
}

absl::StatusOr<std::unique_ptr<RunningServer>> RunningServer::Start(const ServerConfig& config,
                                                                    PlannerBackend backend) {
  if (absl::Status valid = ValidateServerConfig(config); !valid.ok()) return valid;
  if (!backend.plan || !backend.validate) {
    return absl::InvalidArgumentError("backend: plan and validate must be set");
  }
  // Both are process-wide switches read when a builder is made; setting them again is harmless.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  std::unique_ptr<RunningServer> running(new RunningServer());
  ServiceOptions service = config.service;
  service.require_tls = config.tls.enabled();
  running->service_ = std::make_unique<PlannerService>(std::move(backend), std::move(service));
  grpc::ServerBuilder builder;
  builder.AddListeningPort(config.listen, ServerCredentialsFor(config.tls), &running->port_);
  if (!config.probe_listen.empty()) {
    builder.AddListeningPort(config.probe_listen, grpc::InsecureServerCredentials(), &running->probe_port_);
  }
  builder.SetMaxReceiveMessageSize(static_cast<int>(config.max_message_bytes));
  builder.SetMaxSendMessageSize(std::numeric_limits<int32_t>::max());
  builder.RegisterService(running->service_.get());
  running->server_ = builder.BuildAndStart();
  if (running->server_ == nullptr || running->port_ == 0) {
    return absl::UnavailableError(absl::StrCat("listen: cannot listen on ", config.listen));
  }
  if (!config.probe_listen.empty() && running->probe_port_ == 0) {
    return absl::UnavailableError(absl::StrCat("probe-listen: cannot listen on ", config.probe_listen));
  }
  grpc::HealthCheckServiceInterface* health = running->server_->GetHealthCheckService();
  if (health != nullptr) {
    health->SetServingStatus(true);
    health->SetServingStatus(kServiceName, true);
  }
  return running;
}

RunningServer::~RunningServer() {
  if (server_ != nullptr && !shut_down_) Shutdown(std::chrono::milliseconds(0));
}

void RunningServer::Shutdown(std::chrono::milliseconds grace) {
  if (shut_down_) return;
  shut_down_ = true;
  // Load balancers and probes see NOT_SERVING while running calls drain.
  if (grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService()) {
    health->SetServingStatus(false);
  }
  server_->Shutdown(std::chrono::system_clock::now() + grace);
  server_->Wait();
  service_->JoinWorkers();
}

}  // namespace sp::server
