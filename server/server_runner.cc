#include "server/server_runner.h"

#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_builder.h"

namespace sp::server {

absl::StatusOr<std::unique_ptr<RunningServer>> RunningServer::Start(const ServerConfig& config,
                                                                    PlannerBackend backend) {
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
  if (!backend.plan || !backend.validate) {
    return absl::InvalidArgumentError("backend: plan and validate must be set");
  }
  // Both are process-wide switches read when a builder is made; setting them again is harmless.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  std::unique_ptr<RunningServer> running(new RunningServer());
  running->service_ = std::make_unique<PlannerService>(std::move(backend), config.service);
  grpc::ServerBuilder builder;
  builder.AddListeningPort(config.listen, grpc::InsecureServerCredentials(), &running->port_);
  builder.SetMaxReceiveMessageSize(static_cast<int>(config.max_message_bytes));
  builder.SetMaxSendMessageSize(std::numeric_limits<int32_t>::max());
  builder.RegisterService(running->service_.get());
  running->server_ = builder.BuildAndStart();
  if (running->server_ == nullptr || running->port_ == 0) {
    return absl::UnavailableError(absl::StrCat("listen: cannot listen on ", config.listen));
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
