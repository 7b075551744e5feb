// End to end with the production binding (core/plan's PlanSetups): a plan through Plan, through
// StreamPlan and through the client's PlanViaServer equals the in-process PlanSetups result on the
// same mesh and options (every field bit for bit except the stage timings, which are wall-clock);
// many concurrent clients; a >100 MB message; the validator's errors; a real deadline.
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "api/plan_convert.h"
#include "client/grpc_remote.h"
#include "core/mesh/part_generators.h"
#include "core/plan/plan_setups.h"
#include "core/render/page/plan_page.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "server/production_backend.h"
#include "tests/server/test_server.h"

namespace sp::testing {
namespace {

using ::testing::HasSubstr;

// The in-process answer as a message, timings removed.
v1::SetupPlan Expected(const LoadedMesh& mesh, const PlanOptions& options) {
  auto plan = PlanSetups(mesh, options);
  EXPECT_TRUE(plan.ok()) << plan.status();
  v1::SetupPlan message;
  if (plan.ok()) api::SetupPlanToProto(*plan, &message);
  message.mutable_stats()->clear_timings();
  return message;
}

::testing::AssertionResult SamePlan(v1::SetupPlan expected, v1::SetupPlan actual) {
  expected.mutable_stats()->clear_timings();
  actual.mutable_stats()->clear_timings();
  std::string diff;
  google::protobuf::util::MessageDifferencer differencer;
  differencer.ReportDifferencesToString(&diff);
  if (differencer.Compare(expected, actual)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << diff.substr(0, 2000);
}

LoadedMesh LoadArrays(const v1::PlanRequest& request) {
  auto mesh = api::LoadRequestMesh(request.mesh(), {}, 0);
  EXPECT_TRUE(mesh.ok()) << mesh.status();
  return *std::move(mesh);
}

v1::PlanRequest PartRequest(const std::string& name, int resolution, const PlanOptions& options) {
  PartOptions part;
  part.resolution = resolution;
  v1::PlanRequest request = ArraysRequest(*MakePart(name, part));
  api::PlanOptionsToProto(options, request.mutable_tool(), request.mutable_options());
  return request;
}

PlanOptions SmallOptions(uint64_t seed) {
  PlanOptions options;
  options.tool.radius = 1.0;
  options.clusters = 32;
  options.directions = 64;
  options.seed = seed;
  return options;
}

class PlanRpc : public ::testing::Test {
 protected:
  TestServer server_{server::ProductionBackend()};
};

TEST_F(PlanRpc, PlanAndStreamPlanEqualTheInProcessResult) {
  ASSERT_TRUE(server_.ok());
  for (const char* part : {"box", "pocket_box", "overhang"}) {
    const PlanOptions options = SmallOptions(3);
    const v1::PlanRequest request = PartRequest(part, 2, options);
    const v1::SetupPlan expected = Expected(LoadArrays(request), options);

    grpc::ClientContext unary_context;
    v1::PlanResponse response;
    const grpc::Status status = server_.Stub()->Plan(&unary_context, request, &response);
    ASSERT_TRUE(status.ok()) << part << ": " << status.error_message();
    EXPECT_TRUE(SamePlan(expected, response.plan())) << part;

    grpc::ClientContext stream_context;
    auto reader = server_.Stub()->StreamPlan(&stream_context, request);
    std::vector<v1::PlanEvent> events;
    v1::PlanEvent event;
    while (reader->Read(&event)) events.push_back(event);
    ASSERT_TRUE(reader->Finish().ok()) << part;
    ASSERT_FALSE(events.empty());
    ASSERT_TRUE(events.back().has_result()) << part;
    EXPECT_TRUE(SamePlan(expected, events.back().result().plan())) << part;
    // Progress first, in order: a stage never comes back once another has started, and the
    // fraction never drops within a stage.
    std::vector<std::string> seen;
    double last = 0;
    for (size_t i = 0; i + 1 < events.size(); ++i) {
      ASSERT_TRUE(events[i].has_progress()) << part << " event " << i;
      const auto& p = events[i].progress();
      EXPECT_GE(p.fraction(), 0.0);
      EXPECT_LE(p.fraction(), 1.0);
      if (seen.empty() || seen.back() != p.stage()) {
        EXPECT_THAT(seen, ::testing::Not(::testing::Contains(p.stage())))
            << part << ": stage " << p.stage() << " came back";
        seen.push_back(p.stage());
      } else {
        EXPECT_GE(p.fraction(), last) << part << " " << p.stage();
      }
      last = p.fraction();
    }
    ASSERT_GE(seen.size(), 2u) << part;
    EXPECT_EQ(seen.front(), "load");
  }
}

TEST_F(PlanRpc, AutoSetupsAndAlternativesTravelBothWays) {
  ASSERT_TRUE(server_.ok());
  PlanOptions options = SmallOptions(5);
  options.auto_setups = true;
  options.alternatives = 3;
  const v1::PlanRequest request = PartRequest("pocket_box", 2, options);
  EXPECT_TRUE(request.options().auto_setups());
  EXPECT_EQ(request.options().alternatives(), 3);
  const v1::SetupPlan expected = Expected(LoadArrays(request), options);
  grpc::ClientContext context;
  v1::PlanResponse response;
  const grpc::Status status = server_.Stub()->Plan(&context, request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(SamePlan(expected, response.plan()));
  ASSERT_GE(response.plan().alternatives_size(), 1);
  EXPECT_EQ(response.plan().alternatives(0).coverage(), response.plan().coverage());
  for (const v1::Setup& s : response.plan().setups()) EXPECT_FALSE(s.nearest_axis().empty());
}

TEST_F(PlanRpc, PlanViaServerEqualsTheInProcessRunOnAnExampleFile) {
  ASSERT_TRUE(server_.ok());
  const std::string path = std::string(SP_SOURCE_DIR) + "/examples/torus.stl";
  LoadOptions load;
  load.weld.relative_tolerance = 1e-6;
  const PlanOptions options = SmallOptions(11);
  auto local_mesh = LoadMeshFile(path, load);
  ASSERT_TRUE(local_mesh.ok()) << local_mesh.status();
  const v1::SetupPlan expected = Expected(*local_mesh, options);

  struct Recorder : Progress {
    std::vector<std::string> stages;
    void Report(const std::string& stage, double) override {
      if (stages.empty() || stages.back() != stage) stages.push_back(stage);
    }
  } progress;
  PartLoadOptions part_load;
  part_load.mesh = load;
  auto remote = cli::grpc_remote::PlanViaServer({server_.address()}, path, part_load, options, &progress, 120);
  ASSERT_TRUE(remote.ok()) << remote.status();
  v1::SetupPlan actual;
  api::SetupPlanToProto(*remote, &actual);
  EXPECT_TRUE(SamePlan(expected, actual));
  EXPECT_GE(progress.stages.size(), 2u);
}

TEST_F(PlanRpc, ValidatorErrorsAreInvalidArgumentNamingTheOption) {
  ASSERT_TRUE(server_.ok());
  PlanOptions options = SmallOptions(1);
  options.tool.radius = -1;
  grpc::ClientContext context;
  v1::PlanResponse response;
  const grpc::Status status = server_.Stub()->Plan(&context, PartRequest("box", 1, options), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("tool.radius"));
}

TEST_F(PlanRpc, EightClientsTimesTenPlansAllMatchTheInProcessResults) {
  ASSERT_TRUE(server_.ok());
  // Ten distinct (part, seed, setups) cases, computed in-process first.
  std::vector<v1::PlanRequest> requests;
  std::vector<v1::SetupPlan> expected;
  const char* parts[] = {"box", "pocket_box", "slot", "overhang", "bowl"};
  for (int i = 0; i < 10; ++i) {
    PlanOptions options = SmallOptions(100 + i);
    options.setups = 1 + i % 3;
    requests.push_back(PartRequest(parts[i % 5], 1, options));
    expected.push_back(Expected(LoadArrays(requests.back()), options));
  }
  std::atomic<int> matched{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 8; ++c) {
    clients.emplace_back([&, c] {
      auto stub = server_.Stub();
      for (int i = 0; i < 10; ++i) {
        const int k = (c + i) % 10;
        grpc::ClientContext context;
        v1::PlanResponse response;
        if (stub->Plan(&context, requests[k], &response).ok() && SamePlan(expected[k], response.plan())) {
          matched.fetch_add(1);
        }
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(matched.load(), 80);
}

TEST(PlanRpcLimit, MessageOver100MBIsPlannedWhenTheLimitIsRaised) {
  server::ServerConfig config;
  config.max_message_bytes = int64_t{512} << 20;
  TestServer server(server::ProductionBackend(), config);
  ASSERT_TRUE(server.ok());
  // The box plus 4.5 million unreferenced vertices: 108 MB on the wire; the loader drops unused
  // vertices, so the plan is cheap, but the whole message is received and decoded.
  const PlanOptions options = SmallOptions(5);
  v1::PlanRequest request = PartRequest("box", 2, options);
  auto* coordinates = request.mutable_mesh()->mutable_arrays()->mutable_coordinates();
  for (int i = 0; i < 4'500'000; ++i) {
    coordinates->Add(1.0 + (i % 1000) * 1e-3);
    coordinates->Add(2.0 + (i / 1000 % 1000) * 1e-3);
    coordinates->Add(3.0);
  }
  ASSERT_GT(request.ByteSizeLong(), 100u * 1000 * 1000);
  const v1::SetupPlan expected = Expected(LoadArrays(request), options);
  grpc::ClientContext context;
  v1::PlanResponse response;
  const grpc::Status status = server.Stub()->Plan(&context, request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(SamePlan(expected, response.plan()));
}

// PlanRequest.html_page: the response carries the page the CLI writes for the same mesh and plan,
// byte for byte; without the option the field stays empty.
TEST_F(PlanRpc, HtmlPageOptionReturnsTheSamePageAsTheCli) {
  ASSERT_TRUE(server_.ok());
  const PlanOptions options = SmallOptions(5);
  v1::PlanRequest request = PartRequest("pocket_box", 2, options);
  {
    grpc::ClientContext context;
    v1::PlanResponse response;
    ASSERT_TRUE(server_.Stub()->Plan(&context, request, &response).ok());
    EXPECT_TRUE(response.html_page().empty());
  }
  request.set_html_page(true);
  grpc::ClientContext context;
  context.set_wait_for_ready(true);
  v1::PlanResponse response;
  const grpc::Status status = server_.Stub()->Plan(&context, request, &response);
#ifdef SP_HAVE_THREE_JS
  ASSERT_TRUE(status.ok()) << status.error_message();
  auto plan = api::SetupPlanFromProto(response.plan());
  ASSERT_TRUE(plan.ok()) << plan.status();
  PlanPageOptions page;
  page.title = "mesh";  // arrays carry no file name
  page.tool_radius = options.tool.radius;
  page.stepover = options.stepover;
  const auto expected = PlanPageHtml(LoadArrays(request).mesh, *plan, page);
  ASSERT_TRUE(expected.ok()) << expected.status();
  EXPECT_GT(response.html_page().size(), 1000000u);
  EXPECT_TRUE(response.html_page() == *expected) << "the server's page differs from the local one";
#else
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("three.js"));
#endif
}

TEST_F(PlanRpc, ShortDeadlineStopsARealPlanAndTheServerStaysHealthy) {
  ASSERT_TRUE(server_.ok());
  PlanOptions options;
  options.tool.radius = 0.5;
  const v1::PlanRequest request = PartRequest("torus", 5, options);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(50));
  v1::PlanResponse response;
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = server_.Stub()->Plan(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  // How long the server kept computing after the deadline: until the slot is released.
  while (server_.server().service().admitted() > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::printf("torus resolution 5, deadline 50 ms: server released the call after %.3f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  EXPECT_EQ(*cli::grpc_remote::QueryHealth({server_.address()}, "", 10), "SERVING");
}

}  // namespace
}  // namespace sp::testing
