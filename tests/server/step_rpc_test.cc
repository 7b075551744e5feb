// STEP and 3MF through the service: the server reads STEP in a child process (the program
// setup-planner-step-worker) and answers with per-B-rep-face results equal to the in-process
// computation; several solids, bad options, a crashing or hanging reader are INVALID_ARGUMENT and
// the server keeps serving; a 3MF plans like the same mesh as STL.
#include <signal.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "api/plan_convert.h"
#include "core/cad/cad_face_results.h"
#include "core/cad/load_part.h"
#include "core/cad/threemf_io.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "core/plan/plan_setups.h"
#include "core/render/page/base64.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/production_backend.h"
#include "tests/server/test_server.h"

namespace sp::testing {
namespace {

using ::testing::HasSubstr;

std::string StepFile(const std::string& name) {
  auto bytes = ReadFileBytes(std::string(SP_SOURCE_DIR) + "/tests/data/step/" + name);
  EXPECT_TRUE(bytes.ok());
  return bytes.ok() ? *bytes : "";
}

PlanOptions Small() {
  PlanOptions options;
  options.tool.radius = 2.0;
  options.clusters = 32;
  options.directions = 64;
  return options;
}

v1::PlanRequest FileRequest(v1::MeshFormat format, const std::string& bytes, const std::string& name) {
  v1::PlanRequest request;
  request.mutable_mesh()->mutable_file()->set_format(format);
  request.mutable_mesh()->mutable_file()->set_data(bytes);
  request.mutable_mesh()->mutable_file()->set_name(name);
  api::PlanOptionsToProto(Small(), request.mutable_tool(), request.mutable_options());
  return request;
}

// "" = the worker the server finds itself (core/cad/step_subprocess.h, StepWorkerCandidates).
server::ServerConfig WorkerConfig(const std::string& executable = "", double seconds = 60) {
  server::ServerConfig config;
  config.service.step_worker.executable = executable;
  config.service.step_worker.seconds = seconds;
  return config;
}

grpc::Status Call(TestServer& server, const v1::PlanRequest& request, v1::PlanResponse* response) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  return server.Stub()->Plan(&context, request, response);
}

std::string Script(const std::string& name, const std::string& body) {
  const std::string path = std::string(SP_BINARY_DIR) + "/" + name;
  EXPECT_TRUE(WriteFileBytes(path, "#!/bin/sh\n" + body + "\n").ok());
  ::chmod(path.c_str(), 0755);
  return path;
}

// PlanRequest.html_page on a STEP part: the page's per-triangle CAD faces (1-based "FaceN") are the
// response's triangle_cad_face + 1, so hovering names the B-rep face.
TEST(StepRpc, HtmlPageOfAStepPartCarriesItsCadFaces) {
  TestServer server(server::ProductionBackend(), WorkerConfig());
  ASSERT_TRUE(server.ok());
  v1::PlanRequest request = FileRequest(v1::MESH_FORMAT_STEP, StepFile("l_bracket_caxif.stp"), "bracket.stp");
  request.set_html_page(true);
  v1::PlanResponse response;
  const grpc::Status status = Call(server, request, &response);
#ifdef SP_HAVE_THREE_JS
  ASSERT_TRUE(status.ok()) << status.error_message();
  const std::string& page = response.html_page();
  const std::string open = "<script type=\"application/json\" id=\"plan-data\">";
  const size_t start = page.find(open);
  ASSERT_NE(start, std::string::npos);
  const size_t end = page.find("</script>", start);
  const auto data = nlohmann::json::parse(page.substr(start + open.size(), end - start - open.size()));
  EXPECT_EQ(data["title"], "bracket.stp");
  const auto bytes = Base64Decode(data["cad_face_i32"].get<std::string>());
  ASSERT_TRUE(bytes.ok());
  std::vector<int32_t> cad(bytes->size() / 4);
  std::memcpy(cad.data(), bytes->data(), bytes->size());
  ASSERT_EQ(static_cast<int>(cad.size()), response.plan().triangle_cad_face_size());
  for (size_t i = 0; i < cad.size(); ++i) EXPECT_EQ(cad[i], response.plan().triangle_cad_face(i) + 1) << i;
#else
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << status.error_message();
#endif
}

TEST(StepRpc, PlanOfAStepPartReturnsItsCadFacesLikeTheInProcessRun) {
  TestServer server(server::ProductionBackend(), WorkerConfig());
  ASSERT_TRUE(server.ok());
  v1::PlanResponse response;
  const grpc::Status status =
      Call(server, FileRequest(v1::MESH_FORMAT_STEP, StepFile("l_bracket_caxif.stp"), "bracket.stp"), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const v1::MeshSummary& summary = response.mesh();
  EXPECT_EQ(summary.format(), "step");
  EXPECT_EQ(summary.unit(), "mm");
  EXPECT_EQ(summary.unit_mm(), 1.0);
  EXPECT_EQ(summary.topology(), "solid");
  EXPECT_EQ(summary.cad_faces(), 16);
  ASSERT_EQ(summary.solids_size(), 1);
  EXPECT_EQ(summary.solids(0).faces(), 16);
  EXPECT_NEAR(summary.angular_deflection_deg(), 11.459, 1e-3);
  EXPECT_TRUE(summary.closed());
  const v1::SetupPlan& plan = response.plan();
  ASSERT_EQ(plan.cad_faces_size(), 16);
  ASSERT_EQ(plan.triangle_cad_face_size(), plan.face_setup_size());
  EXPECT_EQ(plan.cad_faces(11).name(), "Face12");

  // The same file read, planned and summarised here.
  auto part = LoadPartBytes(StepFile("l_bracket_caxif.stp"), MeshFormat::kStep, "bracket.stp");
  ASSERT_TRUE(part.ok());
  auto local = PlanSetups(part->loaded, Small());
  ASSERT_TRUE(local.ok());
  EXPECT_EQ(std::vector<int32_t>(plan.face_setup().begin(), plan.face_setup().end()), local->face_setup);
  EXPECT_EQ(std::vector<int32_t>(plan.triangle_cad_face().begin(), plan.triangle_cad_face().end()),
            part->source.triangle_face);
  auto expected = CadFaceResults(part->loaded.mesh, local->face_setup, static_cast<int32_t>(local->setups.size()),
                                 part->source.triangle_face, part->source.face_count);
  ASSERT_TRUE(expected.ok());
  auto received = api::CadFacesFromProto(plan);
  ASSERT_TRUE(received.ok()) << received.status();
  ASSERT_EQ(received->size(), expected->size());
  double area = 0;
  for (size_t k = 0; k < expected->size(); ++k) {
    EXPECT_EQ((*received)[k].face, (*expected)[k].face);
    EXPECT_EQ((*received)[k].setup, (*expected)[k].setup);
    EXPECT_EQ((*received)[k].split, (*expected)[k].split);
    EXPECT_EQ((*received)[k].area, (*expected)[k].area);
    EXPECT_EQ((*received)[k].area_per_setup, (*expected)[k].area_per_setup);
    area += (*received)[k].area;
  }
  EXPECT_NEAR(area, plan.total_area(), 1e-9 * plan.total_area());
}

TEST(StepRpc, SeveralSolidsAndBadStepOptionsAreInvalidArgument) {
  TestServer server(server::ProductionBackend(), WorkerConfig());
  ASSERT_TRUE(server.ok());
  v1::PlanResponse response;
  v1::PlanRequest four = FileRequest(v1::MESH_FORMAT_STEP, StepFile("pr2_four_solids.stp"), "four.stp");
  grpc::Status status = Call(server, four, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("mesh.file four.stp"));
  EXPECT_THAT(status.error_message(), HasSubstr("4 solids"));
  EXPECT_THAT(status.error_message(), HasSubstr("solid 4"));
  EXPECT_THAT(status.error_message(), HasSubstr("load.step_all_solids"));

  four.mutable_load()->set_step_solid(3);
  status = Call(server, four, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.mesh().planned_solids_size(), 1);
  EXPECT_EQ(response.mesh().planned_solids(0), 3);
  EXPECT_EQ(response.mesh().solids_size(), 4);

  v1::PlanRequest bad = FileRequest(v1::MESH_FORMAT_STEP, StepFile("l_bracket_caxif.stp"), "b.stp");
  bad.mutable_load()->set_step_angular_deflection_deg(500);
  status = Call(server, bad, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("load.step_angular_deflection_deg"));
}

TEST(StepRpc, AFileThatCrashesOpenCascadeIsInvalidArgumentAndTheServerKeepsServing) {
  TestServer server(server::ProductionBackend(), WorkerConfig());
  ASSERT_TRUE(server.ok());
  auto bytes =
      ReadFileBytes(std::string(SP_SOURCE_DIR) + "/tests/data/fuzz/step/regression-occt-segv-unclosed-point.stp");
  ASSERT_TRUE(bytes.ok());
  v1::PlanResponse response;
  const grpc::Status status = Call(server, FileRequest(v1::MESH_FORMAT_STEP, *bytes, "typo.stp"), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(),
              HasSubstr("mesh.file typo.stp: OpenCASCADE crashed reading the STEP file (signal 11"));
  EXPECT_TRUE(Call(server, FileRequest(v1::MESH_FORMAT_STEP, StepFile("plate_caxif.stp"), "p.stp"), &response).ok());
}

TEST(StepRpc, ACrashingOrHangingReaderIsAnErrorAndTheServerKeepsServing) {
  const std::string crash = Script("step_worker_crash.sh", "kill -SEGV $$");
  // The hanging worker writes its process id (exec keeps it) so the test can see it was ended.
  const std::string hang_pid_file = std::string(SP_BINARY_DIR) + "/step_worker_hang.pid";
  std::remove(hang_pid_file.c_str());
  const std::string hang = Script("step_worker_hang.sh", "echo $$ > " + hang_pid_file + "\nexec sleep 30");
  const std::string bytes = StepFile("l_bracket_caxif.stp");
  {
    TestServer server(server::ProductionBackend(), WorkerConfig(crash));
    ASSERT_TRUE(server.ok());
    v1::PlanResponse response;
    const grpc::Status status = Call(server, FileRequest(v1::MESH_FORMAT_STEP, bytes, "c.stp"), &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr("mesh.file c.stp: OpenCASCADE crashed"));
    EXPECT_THAT(status.error_message(), HasSubstr("signal 11"));
    // Still serving: an STL plan right after.
    v1::PlanRequest stl = ArraysRequest(*MakePart("box", {}));
    api::PlanOptionsToProto(Small(), stl.mutable_tool(), stl.mutable_options());
    EXPECT_TRUE(Call(server, stl, &response).ok());
  }
  {
    TestServer server(server::ProductionBackend(), WorkerConfig(hang, 0.5));
    ASSERT_TRUE(server.ok());
    v1::PlanResponse response;
    const grpc::Status status = Call(server, FileRequest(v1::MESH_FORMAT_STEP, bytes, "h.stp"), &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr("longer than the limit (0.5 s, --step-timeout)"));
    // The hung worker was killed and reaped before the call returned (its sleep had 30 s to go),
    // not left behind.
    auto pid_text = ReadFileBytes(hang_pid_file);
    ASSERT_TRUE(pid_text.ok()) << "the hanging worker never ran";
    const pid_t pid = static_cast<pid_t>(std::stol(*pid_text));
    ASSERT_GT(pid, 0);
    EXPECT_EQ(::kill(pid, 0), -1) << "worker " << pid << " still exists";
    EXPECT_EQ(errno, ESRCH);
    // And the same server serves again: an STL plan right after.
    v1::PlanRequest stl = ArraysRequest(*MakePart("box", {}));
    api::PlanOptionsToProto(Small(), stl.mutable_tool(), stl.mutable_options());
    EXPECT_TRUE(Call(server, stl, &response).ok());
  }
}

TEST(StepRpc, ThreeMfPlansLikeTheSameMeshAsStl) {
  TestServer server(server::ProductionBackend(), WorkerConfig());
  ASSERT_TRUE(server.ok());
  // Coordinates on a 1/4 grid survive lib3mf's six-decimal writer exactly.
  const TriangleMesh block =
      VoxelSolid({0, 1, 2.5, 4}, {0, 1.5, 3}, {0, 0.75, 2}, [](int i, int, int k) { return !(k == 1 && i == 1); });
  ThreeMfModel model;
  model.objects.push_back({block, {}});
  model.build.push_back({0, kIdentityAffine});
  auto threemf = Write3mf(model);
  ASSERT_TRUE(threemf.ok());
  v1::PlanResponse from_3mf, from_stl;
  ASSERT_TRUE(Call(server, FileRequest(v1::MESH_FORMAT_3MF, *threemf, "b.3mf"), &from_3mf).ok());
  ASSERT_TRUE(
      Call(server, FileRequest(v1::MESH_FORMAT_STL, SerializeStl(block, StlEncoding::kBinary), "b.stl"), &from_stl)
          .ok());
  EXPECT_EQ(from_3mf.mesh().format(), "3mf");
  EXPECT_EQ(from_3mf.mesh().unit(), "mm");
  EXPECT_EQ(from_3mf.plan().cad_faces_size(), 0);
  EXPECT_EQ(std::vector<int32_t>(from_3mf.plan().face_setup().begin(), from_3mf.plan().face_setup().end()),
            std::vector<int32_t>(from_stl.plan().face_setup().begin(), from_stl.plan().face_setup().end()));
  EXPECT_EQ(from_3mf.plan().served_quality(), from_stl.plan().served_quality());
}

}  // namespace
}  // namespace sp::testing
