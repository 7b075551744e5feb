// The service mechanics with a scripted backend (no planning): health, reflection, bad input,
// deadlines, cancellation, the concurrency limit, INTERNAL without a crash, progress streaming,
// many concurrent clients, a message over 100 MB, and the request log.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "api/plan_convert.h"
#include "api/sha256.h"
#include "client/grpc_remote.h"
#include "core/mesh/load_mesh.h"
#include "core/mesh/part_generators.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "reflection_wire.pb.h"
#include "tests/server/test_server.h"

namespace sp::testing {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

// The stop_to_free_ms of the first log line of a stopped call (a deadline shows as CANCELLED there
// when gRPC cancelled the call at its deadline before the worker saw it expire), waiting for the
// line: the log is written when the call finishes, just after its worker is released. -1 if the
// field is missing.
double StopToFreeMs(LogCapture& log) {
  const auto give_up = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < give_up) {
    for (const std::string& line : log.Lines()) {
      if (line.find("status=CANCELLED") == std::string::npos &&
          line.find("status=DEADLINE_EXCEEDED") == std::string::npos) {
        continue;
      }
      const size_t at = line.find("stop_to_free_ms=");
      return at == std::string::npos ? -1.0 : std::atof(line.c_str() + at + 16);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1.0;
}

// What the scripted planner does; shared by every call of one test.
struct Script {
  enum class Mode { kAnswer, kUntilStopped, kUntilReleased, kThrow };
  std::atomic<Mode> mode{Mode::kAnswer};
  std::atomic<int> started{0};
  std::atomic<int> stopped_by_token{0};
  std::mutex mutex;
  std::condition_variable cv;
  bool released = false;

  void Release() {
    std::lock_guard<std::mutex> lock(mutex);
    released = true;
    cv.notify_all();
  }
  void WaitStarted(int n) {
    while (started.load() < n) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
};

// A plan that depends on the mesh and every option, so a mixed-up reply would show.
SetupPlan AnswerFor(const LoadedMesh& mesh, const PlanOptions& options) {
  SetupPlan plan;
  const int64_t faces = static_cast<int64_t>(mesh.mesh.faces.size());
  for (int k = 0; k < options.setups; ++k) {
    Setup s;
    s.direction = {0.0, 0.0, k % 2 == 0 ? 1.0 : -1.0};
    s.rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    s.quaternion = {1, 0, 0, 0};
    s.face_count = faces / options.setups;
    s.area = options.tool.radius + k;
    s.patches.push_back({s.face_count, s.area, {0, 1, 2}});
    plan.setups.push_back(s);
  }
  for (int64_t f = 0; f < faces; ++f) plan.face_setup.push_back(static_cast<int32_t>(f % options.setups));
  plan.objective = static_cast<double>(options.seed) + 0.25;
  plan.total_area = mesh.report.surface_area;
  plan.coverage = 1.0;
  plan.stats.faces = faces;
  plan.stats.samples = options.samples;
  return plan;
}

server::PlannerBackend ScriptedBackend(Script* script) {
  server::PlannerBackend backend;
  backend.validate = [](const PlanOptions& options, const LoadedMesh&) {
    if (options.tool.radius < 0) return absl::InvalidArgumentError("tool.radius: negative");
    return absl::OkStatus();
  };
  backend.plan = [script](const LoadedMesh& mesh, const PlanOptions& options, const StopToken& stop,
                          Progress* progress) -> absl::StatusOr<SetupPlan> {
    script->started.fetch_add(1);
    switch (script->mode.load()) {
      case Script::Mode::kAnswer:
        break;
      case Script::Mode::kUntilStopped:
        while (!stop.StopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        script->stopped_by_token.fetch_add(1);
        return stop.Check();
      case Script::Mode::kUntilReleased: {
        std::unique_lock<std::mutex> lock(script->mutex);
        script->cv.wait(lock, [script] { return script->released; });
        break;
      }
      case Script::Mode::kThrow:
        throw std::runtime_error("scripted failure");
    }
    if (progress != nullptr) {
      for (const char* stage : {"sample", "visibility", "mhp"}) {
        for (int i = 0; i <= 4; ++i) progress->Report(stage, i / 4.0);
      }
    }
    return AnswerFor(mesh, options);
  };
  return backend;
}

const TriangleMesh& Box() {
  static const TriangleMesh* kBox = new TriangleMesh(*MakePart("box", {}));
  return *kBox;
}
int BoxFaces() { return static_cast<int>(Box().faces.size()); }
int BoxVertices() { return static_cast<int>(Box().vertices.size()); }

v1::PlanRequest BoxRequest() { return ArraysRequest(Box()); }

grpc::Status CallPlan(TestServer& server, const v1::PlanRequest& request, v1::PlanResponse* response,
                      double timeout_seconds = 30.0) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::milliseconds(static_cast<int64_t>(timeout_seconds * 1000)));
  return server.Stub()->Plan(&context, request, response);
}

TEST(ServerHealth, ReportsServingForServerAndPlannerUntilShutdown) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  auto overall = cli::grpc_remote::QueryHealth({server.address()}, "", 10);
  ASSERT_TRUE(overall.ok()) << overall.status();
  EXPECT_EQ(*overall, "SERVING");
  auto named = cli::grpc_remote::QueryHealth({server.address()}, "setupplanner.v1.SetupPlanner", 10);
  ASSERT_TRUE(named.ok()) << named.status();
  EXPECT_EQ(*named, "SERVING");
  auto unknown = cli::grpc_remote::QueryHealth({server.address()}, "no.such.Service", 10);
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kNotFound);
  server.server().Shutdown(std::chrono::milliseconds(0));
  EXPECT_FALSE(cli::grpc_remote::QueryHealth({server.address()}, "", 2).ok());
}

TEST(ServerReflection, ListsTheServiceAndDescribesItsFile) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  auto channel = server.Channel();
  // Generated stubs do exactly this; Debian ships no C++ reflection stubs to call instead.
  const grpc::internal::RpcMethod method("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                                         grpc::internal::RpcMethod::BIDI_STREAMING, channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  std::unique_ptr<grpc::ClientReaderWriter<sp_test::reflection::ServerReflectionRequest,
                                           sp_test::reflection::ServerReflectionResponse>>
      stream(grpc::internal::ClientReaderWriterFactory<
             sp_test::reflection::ServerReflectionRequest,
             sp_test::reflection::ServerReflectionResponse>::Create(channel.get(), method, &context));
  sp_test::reflection::ServerReflectionRequest list;
  list.set_list_services("");
  ASSERT_TRUE(stream->Write(list));
  sp_test::reflection::ServerReflectionResponse response;
  ASSERT_TRUE(stream->Read(&response));
  std::vector<std::string> names;
  for (const auto& s : response.list_services_response().service()) names.push_back(s.name());
  EXPECT_THAT(names, ::testing::Contains("setupplanner.v1.SetupPlanner"));

  sp_test::reflection::ServerReflectionRequest symbol;
  symbol.set_file_containing_symbol("setupplanner.v1.SetupPlanner");
  ASSERT_TRUE(stream->Write(symbol));
  ASSERT_TRUE(stream->Read(&response));
  ASSERT_TRUE(response.has_file_descriptor_response()) << response.DebugString();
  ASSERT_GE(response.file_descriptor_response().file_descriptor_proto_size(), 1);
  EXPECT_THAT(response.file_descriptor_response().file_descriptor_proto(0),
              HasSubstr("setupplanner/v1/setup_planner.proto"));
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

struct BadInput {
  const char* name;
  std::function<void(v1::PlanRequest*)> spoil;
  const char* message;  // the status message must contain this
};

class ServerBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(ServerBadInput, IsInvalidArgumentNamingTheField) {
  Script script;
  server::ServerConfig config;
  config.service.max_faces = 200;
  TestServer server(ScriptedBackend(&script), config);
  ASSERT_TRUE(server.ok());
  v1::PlanRequest request = BoxRequest();
  GetParam().spoil(&request);
  v1::PlanResponse response;
  const grpc::Status status = CallPlan(server, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr(GetParam().message));
  EXPECT_EQ(script.started.load(), 0) << "bad input must not reach the planner";
  // The server is still serving after the bad request.
  EXPECT_TRUE(CallPlan(server, BoxRequest(), &response).ok());
}

INSTANTIATE_TEST_SUITE_P(
    Classes, ServerBadInput,
    ::testing::Values(
        BadInput{"NoMesh", [](v1::PlanRequest* r) { r->clear_mesh(); }, "mesh: neither"},
        BadInput{"CoordinatesNotTriples",
                 [](v1::PlanRequest* r) { r->mutable_mesh()->mutable_arrays()->add_coordinates(1); },
                 "mesh.arrays: vertex coordinate count"},
        BadInput{"IndicesNotTriples", [](v1::PlanRequest* r) { r->mutable_mesh()->mutable_arrays()->add_indices(0); },
                 "mesh.arrays: triangle index count"},
        BadInput{"IndexOutOfRange", [](v1::PlanRequest* r) { r->mutable_mesh()->mutable_arrays()->set_indices(7, 99); },
                 "mesh.arrays: triangle 2 has vertex index 99 out of range"},
        BadInput{"NegativeIndex", [](v1::PlanRequest* r) { r->mutable_mesh()->mutable_arrays()->set_indices(0, -1); },
                 "triangle 0 has vertex index -1"},
        BadInput{"NonFiniteCoordinate",
                 [](v1::PlanRequest* r) { r->mutable_mesh()->mutable_arrays()->set_coordinates(4, std::nan("")); },
                 "mesh.arrays: vertex 1 has a coordinate that is not finite"},
        BadInput{"NoTriangles", [](v1::PlanRequest* r) { r->mutable_mesh()->mutable_arrays()->clear_indices(); },
                 "mesh.arrays.indices"},
        BadInput{"TooManyFaces",
                 [](v1::PlanRequest* r) {
                   // The box twice over: 2 x 128 faces.
                   auto* indices = r->mutable_mesh()->mutable_arrays()->mutable_indices();
                   const int n = indices->size();
                   for (int i = 0; i < n; ++i) indices->Add(indices->Get(i));
                 },
                 "mesh: 256 faces exceed this server's limit of 200 (--max-faces)"},
        BadInput{"FileFormatUnset", [](v1::PlanRequest* r) { r->mutable_mesh()->mutable_file()->set_data("solid x"); },
                 "mesh.file.format"},
        BadInput{"FileEmpty",
                 [](v1::PlanRequest* r) { r->mutable_mesh()->mutable_file()->set_format(v1::MESH_FORMAT_OFF); },
                 "mesh.file.data"},
        BadInput{"FileCorrupt",
                 [](v1::PlanRequest* r) {
                   auto* file = r->mutable_mesh()->mutable_file();
                   file->set_format(v1::MESH_FORMAT_OFF);
                   file->set_name("part.off");
                   file->set_data("OFF\n3 1 0\n0 0 0\n1 0 0\n");
                 },
                 "mesh.file part.off"},
        BadInput{"WeldToleranceNegative",
                 [](v1::PlanRequest* r) { r->mutable_load()->set_weld_relative_tolerance(-1); },
                 "load.weld_relative_tolerance"},
        BadInput{
            "UnknownClusterMethod",
            [](v1::PlanRequest* r) { r->mutable_options()->set_cluster_method(static_cast<v1::ClusterMethod>(42)); },
            "options.cluster_method: unknown value 42"},
        BadInput{"UnknownAlgorithm",
                 [](v1::PlanRequest* r) { r->mutable_options()->set_algorithm(static_cast<v1::MhpAlgorithm>(7)); },
                 "options.algorithm"},
        BadInput{"ValidatorRejects", [](v1::PlanRequest* r) { r->mutable_tool()->set_radius(-1); }, "tool.radius"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

TEST(ServerDeadline, ExpiredDeadlineStopsThePlanAndTheServerStaysHealthy) {
  Script script;
  script.mode = Script::Mode::kUntilStopped;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  v1::PlanResponse response;
  const auto start = Clock::now();
  const grpc::Status status = CallPlan(server, BoxRequest(), &response, 0.3);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  // The planner itself saw the token trip (not just the client giving up): wait for it.
  while (server.server().service().admitted() > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(script.stopped_by_token.load(), 1);
  std::printf("deadline 0.3 s: call ended after %.3f s\n", seconds);
  // The log line says how long the worker ran on after the deadline (printed, not asserted on).
  const double after_stop = StopToFreeMs(server.log());
  EXPECT_GE(after_stop, 0.0);
  std::printf("worker free %.1f ms after the deadline\n", after_stop);
  script.mode = Script::Mode::kAnswer;
  EXPECT_TRUE(CallPlan(server, BoxRequest(), &response).ok());
  EXPECT_EQ(*cli::grpc_remote::QueryHealth({server.address()}, "", 10), "SERVING");
}

TEST(ServerCancel, CancelledCallStopsThePlanAndTheServerStaysHealthy) {
  Script script;
  script.mode = Script::Mode::kUntilStopped;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  grpc::ClientContext context;
  v1::PlanResponse response;
  grpc::Status status;
  std::thread caller([&] { status = server.Stub()->Plan(&context, BoxRequest(), &response); });
  script.WaitStarted(1);
  context.TryCancel();
  caller.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
  while (server.server().service().admitted() > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(script.stopped_by_token.load(), 1);
  EXPECT_GE(StopToFreeMs(server.log()), 0.0);
  script.mode = Script::Mode::kAnswer;
  EXPECT_TRUE(CallPlan(server, BoxRequest(), &response).ok());
  EXPECT_EQ(*cli::grpc_remote::QueryHealth({server.address()}, "", 10), "SERVING");
}

TEST(ServerCancel, StreamCancelledMidwayStopsThePlan) {
  Script script;
  script.mode = Script::Mode::kUntilStopped;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  grpc::ClientContext context;
  auto reader = server.Stub()->StreamPlan(&context, BoxRequest());
  v1::PlanEvent event;
  ASSERT_TRUE(reader->Read(&event));  // "load" progress arrives before the planner runs
  EXPECT_EQ(event.progress().stage(), "load");
  script.WaitStarted(1);
  context.TryCancel();
  while (reader->Read(&event)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  while (server.server().service().admitted() > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(script.stopped_by_token.load(), 1);
}

TEST(ServerLimit, CallOverTheConcurrencyLimitIsResourceExhausted) {
  Script script;
  script.mode = Script::Mode::kUntilReleased;
  server::ServerConfig config;
  config.service.max_concurrent = 2;
  TestServer server(ScriptedBackend(&script), config);
  ASSERT_TRUE(server.ok());
  std::vector<std::thread> holders;
  std::vector<grpc::Status> held(2);
  for (int i = 0; i < 2; ++i) {
    holders.emplace_back([&, i] {
      v1::PlanResponse response;
      held[i] = CallPlan(server, BoxRequest(), &response);
    });
  }
  script.WaitStarted(2);
  v1::PlanResponse response;
  const grpc::Status unary = CallPlan(server, BoxRequest(), &response);
  EXPECT_EQ(unary.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(unary.error_message(), HasSubstr("--max-concurrent"));
  grpc::ClientContext context;
  auto reader = server.Stub()->StreamPlan(&context, BoxRequest());
  v1::PlanEvent event;
  EXPECT_FALSE(reader->Read(&event));
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  script.Release();
  for (auto& t : holders) t.join();
  for (const auto& s : held) EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_TRUE(CallPlan(server, BoxRequest(), &response).ok());
}

TEST(ServerFailure, ExceptionBecomesInternalAndTheServerKeepsServing) {
  Script script;
  script.mode = Script::Mode::kThrow;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  v1::PlanResponse response;
  const grpc::Status status = CallPlan(server, BoxRequest(), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_THAT(status.error_message(), HasSubstr("scripted failure"));
  script.mode = Script::Mode::kAnswer;
  EXPECT_TRUE(CallPlan(server, BoxRequest(), &response).ok());
}

TEST(ServerStream, ProgressArrivesInStageOrderAndEndsWithTheResult) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  v1::PlanRequest request = BoxRequest();
  request.mutable_options()->set_seed(77);
  grpc::ClientContext context;
  auto reader = server.Stub()->StreamPlan(&context, request);
  std::vector<v1::PlanEvent> events;
  v1::PlanEvent event;
  while (reader->Read(&event)) events.push_back(event);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_GE(events.size(), 2u);
  ASSERT_TRUE(events.back().has_result());
  EXPECT_EQ(events.back().result().plan().objective(), 77.25);
  std::vector<std::string> stages;
  double last_fraction = 0;
  for (size_t i = 0; i + 1 < events.size(); ++i) {
    ASSERT_TRUE(events[i].has_progress()) << "only the last event is the result";
    const auto& p = events[i].progress();
    if (stages.empty() || stages.back() != p.stage()) {
      stages.push_back(p.stage());
    } else {
      EXPECT_GE(p.fraction(), last_fraction) << p.stage();
    }
    last_fraction = p.fraction();
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"load", "sample", "visibility", "mhp"}));
}

TEST(ServerConcurrency, EightClientsTimesTenPlansGetTheirOwnAnswers) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  std::atomic<int> good{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 8; ++c) {
    clients.emplace_back([&, c] {
      auto stub = server.Stub();
      for (int i = 0; i < 10; ++i) {
        v1::PlanRequest request = BoxRequest();
        const uint64_t seed = 1000 * c + i;
        request.mutable_options()->set_seed(seed);
        request.mutable_options()->set_setups(1 + (c + i) % 3);
        grpc::ClientContext context;
        v1::PlanResponse response;
        const grpc::Status status = stub->Plan(&context, request, &response);
        if (status.ok() && response.plan().objective() == seed + 0.25 &&
            response.plan().setups_size() == 1 + (c + i) % 3 && response.plan().face_setup_size() == BoxFaces()) {
          good.fetch_add(1);
        }
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(good.load(), 80);
}

// > 100 MB: the box plus 4.5 million unreferenced vertices (108 MB of coordinates). The loader
// drops unused vertices, so the plan sees the box; the point is that the default limits let the
// message through and the server decodes all of it. With a 64 MiB limit the same request fails.
v1::PlanRequest HugeRequest() {
  v1::PlanRequest request = BoxRequest();
  auto* coordinates = request.mutable_mesh()->mutable_arrays()->mutable_coordinates();
  const int extra = 4'500'000;
  coordinates->Reserve(coordinates->size() + 3 * extra);
  for (int i = 0; i < extra; ++i) {
    coordinates->Add(1.0 + (i % 1000) * 1e-3);
    coordinates->Add(2.0 + (i / 1000 % 1000) * 1e-3);
    coordinates->Add(3.0);
  }
  return request;
}

TEST(ServerLimit, MessageOver100MBIsAcceptedWhenTheLimitIsRaised) {
  Script script;
  server::ServerConfig config;
  config.max_message_bytes = int64_t{512} << 20;
  TestServer server(ScriptedBackend(&script), config);
  ASSERT_TRUE(server.ok());
  const v1::PlanRequest request = HugeRequest();
  ASSERT_GT(request.ByteSizeLong(), 100u * 1000 * 1000);
  v1::PlanResponse response;
  const grpc::Status status = CallPlan(server, request, &response, 120);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.mesh().input_points(), BoxVertices() + 4'500'000);
  EXPECT_EQ(response.mesh().faces(), BoxFaces());
  EXPECT_EQ(response.mesh().vertices(), BoxVertices());
  EXPECT_EQ(response.plan().face_setup_size(), BoxFaces());
}

TEST(ServerLimit, MessageOverTheDefaultLimitIsResourceExhausted) {
  Script script;
  server::ServerConfig config;
  ASSERT_EQ(config.max_message_bytes, int64_t{64} << 20);
  TestServer server(ScriptedBackend(&script), config);
  ASSERT_TRUE(server.ok());
  v1::PlanResponse response;
  const grpc::Status status = CallPlan(server, HugeRequest(), &response, 120);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_EQ(script.started.load(), 0);
}

TEST(ServerLog, OneLinePerRequestWithSizeFacesStatusAndTime) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  v1::PlanResponse response;
  const v1::PlanRequest request = BoxRequest();
  ASSERT_TRUE(CallPlan(server, request, &response).ok());
  v1::PlanRequest bad = request;
  bad.clear_mesh();
  EXPECT_FALSE(CallPlan(server, bad, &response).ok());
  const auto lines = server.log().Lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_THAT(lines[0], HasSubstr(absl::StrCat("Plan peer=ipv4:127.0.0.1:")));
  EXPECT_THAT(lines[0],
              HasSubstr(absl::StrCat(" bytes=", request.ByteSizeLong(), " faces=", BoxFaces(), " status=OK ms=")));
  EXPECT_THAT(lines[1], HasSubstr("status=INVALID_ARGUMENT"));
  EXPECT_THAT(lines[1], HasSubstr("message=\"mesh: neither arrays nor file is set\""));
}

TEST(ServerMhp, WithoutASolverIsUnimplemented) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  grpc::ClientContext context;
  v1::MhpResponse response;
  const grpc::Status status = server.Stub()->SolveMhp(&context, v1::MhpRequest(), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNIMPLEMENTED);
}

TEST(ServerClient, PlanViaServerReportsUnavailableForNoServer) {
  PlanOptions options;
  const std::string path = std::string(SP_SOURCE_DIR) + "/examples/torus.stl";
  auto plan = cli::grpc_remote::PlanViaServer({"127.0.0.1:1"}, path, {}, options, nullptr, 5);
  EXPECT_EQ(plan.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(plan.status().message()), HasSubstr("127.0.0.1:1"));
}

TEST(ServerClient, PlanViaServerNamesAMissingFile) {
  auto plan = cli::grpc_remote::PlanViaServer({"127.0.0.1:1"}, "/nonexistent/part.stl", {}, {}, nullptr, 5);
  EXPECT_EQ(plan.status().code(), absl::StatusCode::kNotFound);
}

// --- UploadPlan ---------------------------------------------------------------------------

// A W x W grid of unit squares (2 W^2 triangles), large enough to need several chunks.
TriangleMesh Grid(int w) {
  TriangleMesh mesh;
  for (int y = 0; y <= w; ++y) {
    for (int x = 0; x <= w; ++x) mesh.vertices.push_back({double(x), double(y), 0.01 * ((x * 7 + y * 3) % 5)});
  }
  auto at = [w](int x, int y) { return static_cast<int32_t>(y * (w + 1) + x); };
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      mesh.faces.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      mesh.faces.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  }
  return mesh;
}

// The arrays layout of UploadHeader: little-endian doubles, then little-endian uint32 indices.
std::string ArraysBytes(const TriangleMesh& mesh) {
  std::string bytes;
  auto put = [&bytes](uint64_t word, int n) {
    for (int i = 0; i < n; ++i) bytes.push_back(static_cast<char>(word >> (8 * i)));
  };
  for (const Vec3& v : mesh.vertices) {
    for (double c : {v.x, v.y, v.z}) {
      uint64_t word;
      std::memcpy(&word, &c, 8);
      put(word, 8);
    }
  }
  for (const auto& f : mesh.faces) {
    for (int i = 0; i < 3; ++i) put(static_cast<uint32_t>(f[i]), 4);
  }
  return bytes;
}

std::string Sha(const std::string& bytes) {
  api::Sha256 digest;
  digest.Update(bytes);
  return digest.Finish();
}

v1::UploadRequest ArraysHeader(const TriangleMesh& mesh, const std::string& bytes) {
  v1::UploadRequest message;
  v1::UploadHeader* header = message.mutable_header();
  header->mutable_request()->mutable_tool()->set_radius(0.25);
  header->mutable_request()->mutable_options()->set_seed(9);
  header->mutable_arrays()->set_vertices(static_cast<int64_t>(mesh.vertices.size()));
  header->mutable_arrays()->set_faces(static_cast<int64_t>(mesh.faces.size()));
  header->set_total_size(static_cast<int64_t>(bytes.size()));
  header->set_sha256(Sha(bytes));
  return message;
}

struct UploadResult {
  grpc::Status status;
  std::vector<v1::PlanEvent> events;
};

// Sends `header` and then `bytes` in chunks of `chunk_bytes` (none when `send_chunks` is false),
// and reads the answer.
UploadResult Upload(TestServer& server, const v1::UploadRequest& header, const std::string& bytes,
                    size_t chunk_bytes = 65536, bool send_chunks = true) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  auto stub = server.Stub();
  auto stream = stub->UploadPlan(&context);
  UploadResult result;
  if (stream->Write(header) && send_chunks) {
    for (size_t at = 0; at < bytes.size(); at += chunk_bytes) {
      v1::UploadRequest chunk;
      chunk.set_chunk(bytes.substr(at, chunk_bytes));
      if (!stream->Write(chunk)) break;
    }
  }
  if (send_chunks) stream->WritesDone();
  v1::PlanEvent event;
  while (stream->Read(&event)) result.events.push_back(event);
  result.status = stream->Finish();
  return result;
}

TEST(ServerUpload, ChunkedArraysGiveTheStreamPlanAnswer) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  const TriangleMesh grid = Grid(80);  // 12,800 faces: 6561 * 24 + 12800 * 12 bytes, 5 chunks
  const std::string bytes = ArraysBytes(grid);
  ASSERT_GT(bytes.size(), 4u * 65536);
  const v1::UploadRequest header = ArraysHeader(grid, bytes);
  const UploadResult upload = Upload(server, header, bytes);
  ASSERT_TRUE(upload.status.ok()) << upload.status.error_message();
  ASSERT_FALSE(upload.events.empty());
  ASSERT_TRUE(upload.events.back().has_result());
  EXPECT_TRUE(upload.events.front().has_progress());

  v1::PlanRequest same = header.header().request();
  *same.mutable_mesh() = ArraysRequest(grid).mesh();
  grpc::ClientContext context;
  auto reader = server.Stub()->StreamPlan(&context, same);
  v1::PlanEvent event;
  std::vector<v1::PlanEvent> streamed;
  while (reader->Read(&event)) streamed.push_back(event);
  ASSERT_TRUE(reader->Finish().ok());
  // Progress coalesces with the reader's pace, so only the results compare event for event.
  ASSERT_TRUE(streamed.back().has_result());
  EXPECT_EQ(streamed.back().SerializeAsString(), upload.events.back().SerializeAsString());
  for (size_t i = 0; i + 1 < upload.events.size(); ++i) EXPECT_TRUE(upload.events[i].has_progress()) << i;
  EXPECT_EQ(upload.events.back().result().mesh().faces(), 12800);
  const auto lines = server.log().Lines();
  EXPECT_THAT(lines[0], HasSubstr(absl::StrCat("UploadPlan peer=ipv4:127.0.0.1:")));
  EXPECT_THAT(lines[0], HasSubstr(absl::StrCat(" bytes=", bytes.size(), " faces=12800 status=OK")));
}

TEST(ServerUpload, OverTheUploadLimitIsRefusedFromTheHeaderAlone) {
  Script script;
  server::ServerConfig config;
  config.service.max_upload_bytes = 100'000;
  TestServer server(ScriptedBackend(&script), config);
  ASSERT_TRUE(server.ok());
  const TriangleMesh grid = Grid(60);
  const std::string bytes = ArraysBytes(grid);
  ASSERT_GT(bytes.size(), 100'000u);
  // No chunk and no half-close: the answer can only come from the header.
  const UploadResult upload = Upload(server, ArraysHeader(grid, bytes), bytes, 65536, /*send_chunks=*/false);
  EXPECT_EQ(upload.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(upload.status.error_message(), HasSubstr("header.total_size: "));
  EXPECT_THAT(upload.status.error_message(), HasSubstr("--max-upload-mb"));
  EXPECT_EQ(script.started.load(), 0);
}

TEST(ServerUpload, OverTheFaceLimitIsResourceExhaustedForArraysAndFiles) {
  Script script;
  server::ServerConfig config;
  config.service.max_faces = 200;
  TestServer server(ScriptedBackend(&script), config);
  ASSERT_TRUE(server.ok());
  const TriangleMesh grid = Grid(11);  // 242 faces
  const std::string bytes = ArraysBytes(grid);
  const UploadResult arrays = Upload(server, ArraysHeader(grid, bytes), bytes, 65536, /*send_chunks=*/false);
  EXPECT_EQ(arrays.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(arrays.status.error_message(),
            "header.arrays.faces: 242 faces exceed this server's limit of 200 (--max-faces)");

  // A file's faces are known once it is read: the same code, naming the mesh.
  std::string off = absl::StrCat("OFF\n", grid.vertices.size(), " ", grid.faces.size(), " 0\n");
  for (const Vec3& v : grid.vertices) absl::StrAppend(&off, v.x, " ", v.y, " ", v.z, "\n");
  for (const auto& f : grid.faces) absl::StrAppend(&off, "3 ", f[0], " ", f[1], " ", f[2], "\n");
  v1::UploadRequest header = ArraysHeader(grid, off);
  header.mutable_header()->mutable_file()->set_format(v1::MESH_FORMAT_OFF);
  const UploadResult file = Upload(server, header, off);
  EXPECT_EQ(file.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(file.status.error_message(), "mesh: 242 faces exceed this server's limit of 200 (--max-faces)");
  EXPECT_EQ(script.started.load(), 0);
}

TEST(ServerUpload, CorruptedChunkIsInvalidArgumentNamingTheDigest) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  const TriangleMesh grid = Grid(40);
  std::string bytes = ArraysBytes(grid);
  const v1::UploadRequest header = ArraysHeader(grid, bytes);
  bytes[bytes.size() / 2] ^= 0x10;
  const UploadResult upload = Upload(server, header, bytes);
  EXPECT_EQ(upload.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(upload.status.error_message(), HasSubstr("header.sha256: the chunks' SHA-256 is "));
  // A chunk under 64 KiB that is not the last.
  const UploadResult small = Upload(server, ArraysHeader(grid, ArraysBytes(grid)), ArraysBytes(grid), 1000);
  EXPECT_EQ(small.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(small.status.error_message(), HasSubstr("chunk 0: 1000 bytes, fewer than 64 KiB"));
  EXPECT_EQ(script.started.load(), 0);
}

TEST(ServerUpload, AnUploadInProgressCountsAgainstTheConcurrencyLimit) {
  Script script;
  server::ServerConfig config;
  config.service.max_concurrent = 1;
  TestServer server(ScriptedBackend(&script), config);
  ASSERT_TRUE(server.ok());
  const TriangleMesh grid = Grid(40);
  const std::string bytes = ArraysBytes(grid);
  grpc::ClientContext upload_context;
  auto stub = server.Stub();
  auto stream = stub->UploadPlan(&upload_context);
  ASSERT_TRUE(stream->Write(ArraysHeader(grid, bytes)));
  // The header is on its way; wait until the server has admitted the upload.
  for (int i = 0; i < 5000 && server.server().service().admitted() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(server.server().service().admitted(), 1);
  v1::PlanResponse response;
  EXPECT_EQ(CallPlan(server, BoxRequest(), &response).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  for (size_t at = 0; at < bytes.size(); at += 65536) {
    v1::UploadRequest chunk;
    chunk.set_chunk(bytes.substr(at, 65536));
    ASSERT_TRUE(stream->Write(chunk));
  }
  stream->WritesDone();
  v1::PlanEvent event;
  while (stream->Read(&event)) {
  }
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_TRUE(CallPlan(server, BoxRequest(), &response).ok());
}

TEST(ServerClient, PlanViaServerStreamsTheFileUnparsed) {
  Script script;
  TestServer server(ScriptedBackend(&script));
  ASSERT_TRUE(server.ok());
  const std::string path = std::string(SP_SOURCE_DIR) + "/examples/torus.stl";
  PlanOptions options;
  options.tool.radius = 0.5;
  options.seed = 4;
  auto plan = cli::grpc_remote::PlanViaServer({server.address()}, path, {}, options, nullptr, 30);
  ASSERT_TRUE(plan.ok()) << plan.status();
  auto local = LoadMeshFile(path, {});
  ASSERT_TRUE(local.ok());
  v1::SetupPlan expected;
  api::SetupPlanToProto(AnswerFor(*local, options), &expected);
  v1::SetupPlan actual;
  api::SetupPlanToProto(*plan, &actual);
  EXPECT_EQ(expected.SerializeAsString(), actual.SerializeAsString());
  EXPECT_THAT(server.log().Lines()[0], HasSubstr("UploadPlan "));
}

}  // namespace
}  // namespace sp::testing
