// Faults against the real service: a client that disconnects in the middle of a progress stream,
// a request cancelled in each pipeline stage (in-process server, production pipeline), and
// SIGTERM to the setup-planner-server binary while clients keep it busy. Each must end cleanly:
// the server keeps serving (or exits with status 0), every admitted call is released, no
// threads are left behind, and under ASan/LSan no memory leaks (LSan fails the process at exit).
#include <signal.h>
#include <sys/wait.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/mesh/part_generators.h"
#include "core/plan/plan_setups.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "server/production_backend.h"
#include "tests/common/run_command.h"
#include "tests/server/test_server.h"

namespace sp::testing {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

int ThreadCount() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  }
  return -1;
}

// Waits (up to 20 s) for `condition`; true when it held.
template <typename F>
bool Eventually(F condition) {
  const auto end = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

v1::PlanRequest PartRequest(const std::string& part, int resolution, int setups) {
  PartOptions options;
  options.resolution = resolution;
  absl::StatusOr<TriangleMesh> mesh = MakePart(part, options);
  EXPECT_TRUE(mesh.ok()) << mesh.status();
  v1::PlanRequest request = ArraysRequest(*mesh);
  request.mutable_tool()->set_radius(0.5);
  request.mutable_options()->set_setups(setups);
  return request;
}

server::ServerConfig Config(int max_concurrent = 4) {
  server::ServerConfig config;
  config.service.worker_threads = 2;
  config.service.max_concurrent = max_concurrent;
  return config;
}

// gRPC keeps process-wide threads once it has started, and oneTBB its worker pool once a
// parallel loop has asked for workers (plans do: the scene build runs in parallel); measure after
// one server has lived and the pool has started.
int BaselineThreads() {
  { TestServer warm_up(server::ProductionBackend(), Config()); }
  std::atomic<uint64_t> sink{0};
  tbb::parallel_for(0, 1 << 12, [&](int i) {
    uint64_t x = static_cast<uint64_t>(i);
    for (int k = 0; k < 20000; ++k) x = x * 6364136223846793005 + 1442695040888963407;
    sink += x & 1;
  });
  return ThreadCount();
}

TEST(Faults, ClientDisconnectingMidStreamLeavesTheServerServing) {
  const int baseline = BaselineThreads();
  {
    TestServer server(server::ProductionBackend(), Config());
    ASSERT_TRUE(server.ok());
    const v1::PlanRequest request = PartRequest("pocket_box", 3, 2);
    for (int round = 0; round < 3; ++round) {
      // Each round its own channel, dropped with the stream still open: the server sees the
      // connection go away with events still to write.
      auto channel = server.Channel();
      auto stub = v1::SetupPlanner::NewStub(channel);
      auto context = std::make_unique<grpc::ClientContext>();
      auto reader = stub->StreamPlan(context.get(), request);
      v1::PlanEvent event;
      ASSERT_TRUE(reader->Read(&event));
      EXPECT_TRUE(event.has_progress());
      context->TryCancel();
      while (reader->Read(&event)) {
      }
      EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
      reader.reset();
      context.reset();
      stub.reset();
      channel.reset();
    }
    EXPECT_TRUE(Eventually([&] { return server.server().service().admitted() == 0; }));
    // Still serving: a full plan succeeds after the three broken streams.
    grpc::ClientContext context;
    v1::PlanResponse response;
    const grpc::Status status = server.Stub()->Plan(&context, request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    EXPECT_EQ(response.plan().setups_size(), 2);
    int cancelled_lines = 0;
    for (const std::string& line : server.log().Lines()) {
      if (line.find("StreamPlan") != std::string::npos && line.find("status=CANCELLED") != std::string::npos) {
        ++cancelled_lines;
      }
    }
    EXPECT_EQ(cancelled_lines, 3);
  }
  EXPECT_TRUE(Eventually([&] { return ThreadCount() <= baseline; }))
      << ThreadCount() << " threads, " << baseline << " before";
}

// Holds the pipeline inside `stage` until the call's stop token trips, so the client's cancel
// lands in exactly that stage.
class StageGate : public Progress {
 public:
  StageGate(std::string stage, const StopToken& stop, Progress* inner)
      : stage_(std::move(stage)), stop_(stop), inner_(inner) {}
  void Report(const std::string& stage, double fraction) override {
    if (inner_ != nullptr) inner_->Report(stage, fraction);
    if (stage != stage_ || held_) return;
    held_ = true;
    reached.store(true);
    const auto end = Clock::now() + std::chrono::seconds(60);
    while (!stop_.StopRequested() && Clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  static std::atomic<bool> reached;

 private:
  std::string stage_;
  StopToken stop_;
  Progress* inner_;
  bool held_ = false;
};
std::atomic<bool> StageGate::reached{false};

struct GateResult {
  std::mutex mutex;
  std::vector<absl::Status> statuses;
};

server::PlannerBackend GatedBackend(const std::string& stage, GateResult* result) {
  server::PlannerBackend backend = server::ProductionBackend();
  if (stage == "load") {
    // The service reports "load" itself; hold right after it, before planning starts.
    backend.validate = [](const PlanOptions& options, const LoadedMesh& mesh) {
      StageGate::reached.store(true);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      return ValidatePlanOptions(options, mesh);
    };
  }
  backend.plan = [stage, result](const LoadedMesh& mesh, const PlanOptions& options, const StopToken& stop,
                                 Progress* progress) {
    StageGate gate(stage, stop, progress);
    absl::StatusOr<SetupPlan> plan = PlanSetups(mesh, options, stop, &gate);
    std::lock_guard<std::mutex> lock(result->mutex);
    result->statuses.push_back(plan.status());
    return plan;
  };
  return backend;
}

class RecordStages : public Progress {
 public:
  void Report(const std::string& stage, double) override { stages.insert(stage); }
  std::set<std::string> stages;
};

TEST(Faults, CancelInEachStageEndsTheCallAndTheServerStillServes) {
  const v1::PlanRequest request = PartRequest("pocket_box", 2, 3);
  const std::vector<std::string> stages = {"load",   "sample",      "scene",  "visibility", "mhp",
                                           "search", "more_setups", "assign", "refine",     "report"};
  {
    // Every stage named here is one the pipeline really goes through for this request.
    absl::StatusOr<TriangleMesh> mesh = MakePart("pocket_box", PartOptions{2, 4.0});
    ASSERT_TRUE(mesh.ok());
    std::vector<double> coordinates;
    std::vector<int64_t> indices;
    for (const Vec3& v : mesh->vertices) coordinates.insert(coordinates.end(), {v.x, v.y, v.z});
    for (const Face& f : mesh->faces) indices.insert(indices.end(), {f[0], f[1], f[2]});
    absl::StatusOr<LoadedMesh> loaded = LoadMeshArrays(coordinates, indices, "pocket_box");
    ASSERT_TRUE(loaded.ok());
    PlanOptions options;
    options.tool.radius = 0.5;
    options.setups = 3;
    RecordStages record;
    ASSERT_TRUE(PlanSetups(*loaded, options, {}, &record).ok());
    for (size_t i = 1; i < stages.size(); ++i) {
      EXPECT_TRUE(record.stages.count(stages[i])) << stages[i] << " is not a stage";
    }
  }
  const int baseline = BaselineThreads();
  for (const std::string& stage : stages) {
    SCOPED_TRACE(stage);
    GateResult result;
    StageGate::reached.store(false);
    {
      TestServer server(GatedBackend(stage, &result), Config());
      ASSERT_TRUE(server.ok());
      grpc::ClientContext context;
      v1::PlanResponse response;
      grpc::Status status;
      std::thread call([&] { status = server.Stub()->Plan(&context, request, &response); });
      const bool reached = Eventually([] { return StageGate::reached.load(); });
      EXPECT_TRUE(reached) << "the pipeline never reported " << stage;
      context.TryCancel();
      call.join();
      EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
      EXPECT_TRUE(Eventually([&] { return server.server().service().admitted() == 0; }));
      {
        std::lock_guard<std::mutex> lock(result.mutex);
        ASSERT_EQ(result.statuses.size(), 1u);
        // Cancelled from its own stop token, whatever stage it was in; only a cancel that lands
        // after the last check ("report") may let the finished plan through.
        if (stage != "report" || !result.statuses[0].ok()) {
          EXPECT_EQ(result.statuses[0].code(), absl::StatusCode::kCancelled) << result.statuses[0];
        }
      }
      // Still serving: a request rejected before planning (so the gate does not hold it).
      grpc::ClientContext again;
      again.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
      v1::PlanResponse second;
      v1::PlanRequest bad = request;
      bad.mutable_tool()->set_radius(-1);
      const grpc::Status rejected = server.Stub()->Plan(&again, bad, &second);
      EXPECT_EQ(rejected.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    }
  }
  EXPECT_TRUE(Eventually([&] { return ThreadCount() <= baseline; }))
      << ThreadCount() << " threads, " << baseline << " before";
}

// The real binary: SIGTERM while several clients keep more calls open than it admits.
TEST(Faults, SigtermUnderLoadDrainsAndExitsZero) {
  const std::string server_binary = std::string(SP_BINARY_DIR) + "/server/setup-planner-server";
  const std::string log_path = std::string(SP_BINARY_DIR) + "/test_scratch/sigterm_server.log";
  std::filesystem::create_directories(std::string(SP_BINARY_DIR) + "/test_scratch");
  // A log left by an earlier run would give its stale port before the child truncates the file,
  // and the SIGTERM would reach a server that has not installed its handler yet.
  std::filesystem::remove(log_path);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(log_path.c_str(), "w", stderr);
    ::execl(server_binary.c_str(), server_binary.c_str(), "--listen=127.0.0.1:0", "--max_concurrent=2", "--workers=2",
            "--shutdown_grace_seconds=2", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  int port = 0;
  ASSERT_TRUE(Eventually([&] {
    const std::string log = ReadWholeFile(log_path);
    std::smatch m;
    if (std::regex_search(log, m, std::regex("listening on port (\\d+)"))) port = std::stoi(m[1]);
    return port > 0;
  })) << ReadWholeFile(log_path);

  const std::string address = "127.0.0.1:" + std::to_string(port);
  const v1::PlanRequest request = PartRequest("pocket_box", 2, 2);
  std::mutex mutex;
  std::map<grpc::StatusCode, int> codes;
  std::atomic<bool> stop{false};
  std::atomic<int> answered{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 4; ++c) {  // 2x the concurrency limit
    clients.emplace_back([&] {
      auto stub = v1::SetupPlanner::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
      for (int i = 0; i < 200 && !stop.load(); ++i) {
        grpc::ClientContext context;
        context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
        v1::PlanResponse response;
        const grpc::Status status = stub->Plan(&context, request, &response);
        answered.fetch_add(1);
        std::lock_guard<std::mutex> lock(mutex);
        ++codes[status.error_code()];
        if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        if (status.error_code() == grpc::StatusCode::UNAVAILABLE) break;
      }
    });
  }
  ASSERT_TRUE(Eventually([&] { return answered.load() >= 4; }));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int wstatus = 0;
  ASSERT_EQ(::waitpid(pid, &wstatus, 0), pid);
  stop.store(true);
  for (std::thread& t : clients) t.join();
  const std::string log = ReadWholeFile(log_path);
  ASSERT_TRUE(WIFEXITED(wstatus)) << log;
  EXPECT_EQ(WEXITSTATUS(wstatus), 0) << log;
  EXPECT_THAT(log, HasSubstr("SIGTERM received, shutting down"));
  EXPECT_THAT(log, HasSubstr("setup-planner-server: stopped"));
  // Only the answers a draining server may give.
  for (const auto& [code, count] : codes) {
    EXPECT_TRUE(code == grpc::StatusCode::OK || code == grpc::StatusCode::RESOURCE_EXHAUSTED ||
                code == grpc::StatusCode::CANCELLED || code == grpc::StatusCode::UNAVAILABLE)
        << "code " << code << " x" << count;
  }
  EXPECT_GT(codes[grpc::StatusCode::OK], 0);
}

}  // namespace
}  // namespace sp::testing
