// Builds and runs the gRPC server around a PlannerService: listening address and its transport
// credentials (server/tls_credentials.h), message-size limits, the standard grpc.health.v1.Health
// service, server reflection (v1alpha in gRPC 1.51) and graceful shutdown. Health and reflection
// need no token and no client certificate beyond what the TLS handshake asks for: probes and
// tools (grpcurl, Kubernetes' gRPC probe) reach them as they are. Used by setup-planner-server (server/main.cc) and, on
// a loopback port, by the tests.
#ifndef SETUP_PLANNER_SERVER_SERVER_RUNNER_H_
#define SETUP_PLANNER_SERVER_SERVER_RUNNER_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/server.h"
#include "server/planner_service.h"
#include "server/tls_credentials.h"

namespace sp::server {

inline constexpr char kServiceName[] = "setupplanner.v1.SetupPlanner";

struct ServerConfig {
  // host:port; port 0 picks a free one (RunningServer::port() tells which). Loopback by default:
  // a server started by hand is not reachable from the network until it is told to be.
  std::string listen = "127.0.0.1:50051";
  // TLS on `listen` (mutual TLS with client_ca_file); off when empty.
  TlsFiles tls;
  // With TLS: a second, plaintext host:port for probes that cannot speak TLS (Kubernetes' gRPC
  // probe). It serves health and reflection; the planner's calls on it are UNAUTHENTICATED.
  // Empty: none.
  std::string probe_listen;
  // Largest single request message, in bytes (gRPC's own default is 4 MiB). Large meshes are
  // streamed in chunks by UploadPlan, so this stays modest. Responses are bounded only by
  // protobuf's 2 GiB: a plan of several million faces carries tens of MiB of per-face results.
  int64_t max_message_bytes = int64_t{64} << 20;
  ServiceOptions service;
};

// The one validator of a ServerConfig (and its ServiceOptions): InvalidArgument naming the flag;
// the TLS files and the token file are read once to check them.
absl::Status ValidateServerConfig(const ServerConfig& config);

// True for addresses only this machine can reach: 127.0.0.0/8, [::1], localhost, unix: sockets.
bool IsLoopbackAddress(const std::string& listen);

class RunningServer {
 public:
  // InvalidArgument naming the field for a bad config; Unavailable when the address cannot be
  // bound.
  static absl::StatusOr<std::unique_ptr<RunningServer>> Start(const ServerConfig& config, PlannerBackend backend);
  // Shuts down (grace 0) if still running.
  ~RunningServer();

  int port() const { return port_; }
  // The --probe-listen port (0 when there is none).
  int probe_port() const { return probe_port_; }
  PlannerService& service() { return *service_; }

  // Health goes NOT_SERVING, new calls are refused, calls still running after `grace` are
  // cancelled (their stop tokens trip), and this returns once every call has finished.
  void Shutdown(std::chrono::milliseconds grace);

 private:
  RunningServer() = default;

  // Declared before server_ so that the server is destroyed first.
  std::unique_ptr<PlannerService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  int probe_port_ = 0;
  bool shut_down_ = false;
};

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_SERVER_RUNNER_H_
