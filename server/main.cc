// setup-planner-server: the gRPC service. Serves grpc.health.v1.Health, server reflection and
// setupplanner.v1.SetupPlanner.
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/grpcpp.h"
#include "grpcpp/health_check_service_interface.h"
#include "setupplanner/v1/setup_planner.grpc.pb.h"

ABSL_FLAG(std::string, listen, "0.0.0.0:50051", "address:port to listen on");

namespace {

class SetupPlannerService final : public setupplanner::v1::SetupPlanner::Service {
  grpc::Status GetServerInfo(grpc::ServerContext*, const setupplanner::v1::GetServerInfoRequest*,
                             setupplanner::v1::GetServerInfoResponse* response) override {
    response->set_version("0.1.0");
    return grpc::Status::OK;
  }
};

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("setup-planner-server [--listen ADDR]");
  absl::ParseCommandLine(argc, argv);
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  SetupPlannerService service;
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(absl::GetFlag(FLAGS_listen), grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    std::fprintf(stderr, "setup-planner-server: cannot listen on %s\n",
                 absl::GetFlag(FLAGS_listen).c_str());
    return 1;
  }
  std::fprintf(stderr, "setup-planner-server: listening on port %d\n", port);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server->Shutdown();
  return 0;
}
