// Helpers for the server tests: an in-process server on a loopback port (127.0.0.1:0), a log
// sink that keeps the request lines, and requests built from core meshes.
#ifndef SETUP_PLANNER_TESTS_SERVER_TEST_SERVER_H_
#define SETUP_PLANNER_TESTS_SERVER_TEST_SERVER_H_

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/mesh/triangle_mesh.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "server/server_runner.h"
#include "setupplanner/v1/setup_planner.grpc.pb.h"

namespace sp::testing {

namespace v1 = ::setupplanner::v1;

class LogCapture {
 public:
  std::function<void(const std::string&)> Sink() {
    return [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(mutex_);
      lines_.push_back(line);
    };
  }
  std::vector<std::string> Lines() {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_;
  }

 private:
  std::mutex mutex_;
  std::vector<std::string> lines_;
};

// Starts `backend` on 127.0.0.1:<free port>; fails the test when it cannot.
class TestServer {
 public:
  TestServer(server::PlannerBackend backend, server::ServerConfig config = {}) {
    config.listen = "127.0.0.1:0";
    if (!config.service.log) config.service.log = log_.Sink();
    auto running = server::RunningServer::Start(config, std::move(backend));
    EXPECT_TRUE(running.ok()) << running.status();
    if (running.ok()) server_ = std::move(*running);
  }

  bool ok() const { return server_ != nullptr; }
  server::RunningServer& server() { return *server_; }
  std::string address() const { return absl::StrCat("127.0.0.1:", server_->port()); }
  LogCapture& log() { return log_; }

  std::shared_ptr<grpc::Channel> Channel() const { return Channel(grpc::InsecureChannelCredentials()); }
  // A channel of its own (its own connection: no subchannel shared with another channel) with
  // `credentials`, to the server's port or to `port`.
  std::shared_ptr<grpc::Channel> Channel(std::shared_ptr<grpc::ChannelCredentials> credentials, int port = 0) const {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(-1);
    args.SetMaxSendMessageSize(-1);
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    const std::string target = port == 0 ? address() : absl::StrCat("127.0.0.1:", port);
    return grpc::CreateCustomChannel(target, std::move(credentials), args);
  }
  std::unique_ptr<v1::SetupPlanner::Stub> Stub() const { return v1::SetupPlanner::NewStub(Channel()); }

 private:
  LogCapture log_;  // outlives the server, which logs until it has shut down
  std::unique_ptr<server::RunningServer> server_;
};

inline void MeshToArrays(const TriangleMesh& mesh, v1::MeshArrays* out) {
  for (const Vec3& v : mesh.vertices) {
    out->add_coordinates(v.x);
    out->add_coordinates(v.y);
    out->add_coordinates(v.z);
  }
  for (const Face& f : mesh.faces) {
    for (int c = 0; c < 3; ++c) out->add_indices(f[c]);
  }
}

inline v1::PlanRequest ArraysRequest(const TriangleMesh& mesh) {
  v1::PlanRequest request;
  MeshToArrays(mesh, request.mutable_mesh()->mutable_arrays());
  return request;
}

}  // namespace sp::testing

#endif  // SETUP_PLANNER_TESTS_SERVER_TEST_SERVER_H_
