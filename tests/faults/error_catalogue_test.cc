// Every class of bad input listed in docs/ERRORS.md, through both front doors: the CLI binary
// (`setup-planner plan`, exit code and stderr) and the service (setup-planner's Plan RPC on an
// in-process server with the production backend, status code and message). Each row asserts the
// stable part of the message (everything after the file name), which docs/ERRORS.md quotes.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "server/production_backend.h"
#include "tests/common/run_command.h"
#include "tests/server/test_server.h"

namespace sp::testing {
namespace {

using ::testing::HasSubstr;

std::string Packed(const std::vector<float>& floats) {
  return std::string(reinterpret_cast<const char*>(floats.data()), floats.size() * 4);
}

std::string BinaryStl(uint32_t announced, const std::vector<float>& records) {
  std::string s(80, '\0');
  s.append(reinterpret_cast<const char*>(&announced), 4);
  s += Packed(records);
  return s;
}

const char kPlyHeader[] =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

struct FileCase {
  const char* name;  // test name
  const char* file;  // file name (its extension picks the format)
  std::string contents;
  std::string message;       // stable part, after "<file>: " (CLI) and "mesh.file <file>: " (service)
  std::string service = "";  // the whole service message when it differs from that
};

std::vector<FileCase> FileCases() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  return {
      {"EmptyStl", "empty.stl", "", "the file is empty", "mesh.file.data: the file is empty"},
      {"EmptyObj", "empty.obj", "", "the file is empty", "mesh.file.data: the file is empty"},
      {"TruncatedBinaryStl", "truncated.stl", BinaryStl(10, std::vector<float>(30, 0.0f)),
       "truncated or corrupt binary STL: the header announces 10 triangles (584 bytes) but the "
       "file has 204 bytes"},
      {"TruncatedAsciiStl", "truncated_ascii.stl",
       "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n",
       "file ends inside the facet starting on line 2 (truncated?)"},
      {"TruncatedPly", "truncated.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n",
       "element 'vertex' 2 property 'x': missing or malformed value (truncated?)"},
      {"NanInObj", "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
       "line 1: coordinate 'nan' is not finite (NaN or infinity)"},
      {"NanInBinaryStl", "nan.stl",
       BinaryStl(1, {0, 0, 1, nan, 0, 0, 1, 0, 0, 0, 1, 0, 0.0f /* 2 attribute bytes + pad */}).substr(0, 134),
       "triangle 0 vertex 0 has a coordinate that is not finite (NaN or infinity)"},
      {"HugeCountPly", "huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n",
       "element 'vertex' count 4000000000 is outside the accepted range 0..50000000",
       // The service bounds points by 3 x --max-faces (default 5,000,000).
       "mesh.file huge.ply: element 'vertex' count 4000000000 is outside the accepted range "
       "0..15000000"},
      {"HugeCountOff", "huge.off", "OFF\n2000000000 1 0\n0 0 0\n",
       "vertex count 2000000000 is outside the accepted range 0..50000000",
       "mesh.file huge.off: vertex count 2000000000 is outside the accepted range 0..15000000"},
      {"IndexOutOfRangeObj", "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
       "line 4: vertex index 4 is out of range (3 vertices defined so far)"},
      {"IndexOutOfRangeOff", "range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       "line 6 (face 0): vertex index '3' is out of range (3 vertices)"},
  };
}

std::string ScratchDir() {
  const std::string dir = std::string(SP_BINARY_DIR) + "/test_scratch/error_catalogue";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string WriteScratch(const std::string& name, const std::string& bytes) {
  const std::string path = ScratchDir() + "/" + name;
  EXPECT_TRUE(WriteFileBytes(path, bytes).ok());
  return path;
}

std::string Cli() { return std::string(SP_BINARY_DIR) + "/client/setup-planner"; }

server::ServerConfig Config() {
  server::ServerConfig config;
  config.service.worker_threads = 2;
  return config;
}

v1::MeshFormat FormatOf(const std::string& file) {
  const std::string ext = file.substr(file.rfind('.') + 1);
  if (ext == "stl") return v1::MESH_FORMAT_STL;
  if (ext == "obj") return v1::MESH_FORMAT_OBJ;
  if (ext == "ply") return v1::MESH_FORMAT_PLY;
  return v1::MESH_FORMAT_OFF;
}

grpc::Status CallPlan(TestServer& server, const v1::PlanRequest& request, double deadline_seconds = 60.0) {
  grpc::ClientContext context;
  context.set_deadline(
      std::chrono::system_clock::now() +
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(deadline_seconds)));
  v1::PlanResponse response;
  return server.Stub()->Plan(&context, request, &response);
}

TEST(ErrorCatalogue, EveryBadFileClassGivesTheDocumentedCliAndServiceError) {
  TestServer server(server::ProductionBackend(), Config());
  ASSERT_TRUE(server.ok());
  for (const FileCase& c : FileCases()) {
    SCOPED_TRACE(c.name);
    const std::string path = WriteScratch(c.file, c.contents);
    const CommandResult cli = RunCommand(Cli() + " plan " + path + " --tool-radius 1");
    EXPECT_EQ(cli.exit_code, 2);
    EXPECT_EQ(cli.err, "setup-planner plan: " + path + ": " + c.message + "\n");

    v1::PlanRequest request;
    request.mutable_mesh()->mutable_file()->set_format(FormatOf(c.file));
    request.mutable_mesh()->mutable_file()->set_data(c.contents);
    request.mutable_mesh()->mutable_file()->set_name(c.file);
    request.mutable_tool()->set_radius(1);
    const grpc::Status status = CallPlan(server, request);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(status.error_message(),
              c.service.empty() ? "mesh.file " + std::string(c.file) + ": " + c.message : c.service);
  }
}

// Open and non-manifold meshes are results, not errors: they are planned (faces that no setup
// reaches are reported as such) and mesh-info says what is wrong.
TEST(ErrorCatalogue, OpenAndNonManifoldMeshesArePlannedAndReported) {
  const std::string open = WriteScratch("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string non_manifold =
      WriteScratch("nonmanifold.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  CommandResult info = RunCommand(Cli() + " mesh-info " + open);
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_THAT(info.out, HasSubstr("closed        no"));
  EXPECT_THAT(info.out, HasSubstr("boundary edges 3, non-manifold edges 0"));
  info = RunCommand(Cli() + " mesh-info " + non_manifold);
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_THAT(info.out, HasSubstr("boundary edges 6, non-manifold edges 1"));
  for (const std::string& path : {open, non_manifold}) {
    const CommandResult plan = RunCommand(Cli() + " plan " + path + " --tool-radius 0.1");
    EXPECT_EQ(plan.exit_code, 0) << plan.err;
  }
  TestServer server(server::ProductionBackend(), Config());
  ASSERT_TRUE(server.ok());
  v1::PlanRequest request;
  request.mutable_mesh()->mutable_file()->set_format(v1::MESH_FORMAT_OBJ);
  request.mutable_mesh()->mutable_file()->set_data(ReadWholeFile(non_manifold));
  request.mutable_tool()->set_radius(0.1);
  EXPECT_TRUE(CallPlan(server, request).ok());
}

TEST(ErrorCatalogue, OnlyZeroAreaFacesIsRejected) {
  const std::string contents = "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 3 2\n";
  const std::string path = WriteScratch("zeroarea.obj", contents);
  const CommandResult cli = RunCommand(Cli() + " plan " + path + " --tool-radius 1");
  EXPECT_EQ(cli.exit_code, 2);
  EXPECT_EQ(cli.err, "setup-planner plan: mesh: every face is degenerate or a duplicate\n");
  TestServer server(server::ProductionBackend(), Config());
  ASSERT_TRUE(server.ok());
  v1::PlanRequest request;
  request.mutable_mesh()->mutable_file()->set_format(v1::MESH_FORMAT_OBJ);
  request.mutable_mesh()->mutable_file()->set_data(contents);
  request.mutable_tool()->set_radius(1);
  const grpc::Status status = CallPlan(server, request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(status.error_message(), "mesh: every face is degenerate or a duplicate");
}

struct OptionCase {
  const char* name;
  std::string cli_args;     // appended to "plan box.stl"
  std::string cli_message;  // whole stderr line after "setup-planner plan: "
  v1::PlanRequest request;  // tool and options; the box mesh is added
  std::string service_message;
};

std::vector<OptionCase> OptionCases() {
  std::vector<OptionCase> cases;
  auto add = [&](const char* name, std::string cli_args, std::string cli_message, void (*fill)(v1::PlanRequest*),
                 std::string service_message) {
    OptionCase c{name, std::move(cli_args), std::move(cli_message), {}, std::move(service_message)};
    c.request.mutable_tool()->set_radius(1);
    fill(&c.request);
    cases.push_back(std::move(c));
  };
  add(
      "NegativeToolRadius", "--tool-radius -1", "--tool-radius: must be a finite number >= 0",
      [](v1::PlanRequest* r) { r->mutable_tool()->set_radius(-1); }, "tool.radius: must be a finite number >= 0");
  add(
      "NanToolRadius", "--tool-radius nan", "--tool-radius: 'nan' is not a finite number",
      [](v1::PlanRequest* r) { r->mutable_tool()->set_radius(std::nan("")); },
      "tool.radius: must be a finite number >= 0");
  add(
      "AbsurdToolRadius", "--tool-radius 1e9",
      "--tool-radius: 1e+09 is more than 100 times the part's bounding-box diagonal (53.8516)",
      [](v1::PlanRequest* r) { r->mutable_tool()->set_radius(1e9); },
      "tool.radius: 1e+09 is more than 100 times the part's bounding-box diagonal (53.8516)");
  add(
      "ScallopWithZeroRadius", "--tool-radius 0 --stepover 1", "--stepover: a scallop height needs --tool-radius > 0",
      [](v1::PlanRequest* r) {
        r->mutable_tool()->set_radius(0);
        r->mutable_options()->set_stepover(1);
      },
      "stepover: a scallop height needs tool.radius > 0");
  add(
      "SetupsTooMany", "--tool-radius 1 --setups 17", "--setups: 17 is outside 1..16",
      [](v1::PlanRequest* r) { r->mutable_options()->set_setups(17); }, "setups: 17 is outside 1..16");
  add(
      "SetupsNegative", "--tool-radius 1 --setups -1", "--setups: -1 is outside 1..16",
      [](v1::PlanRequest* r) { r->mutable_options()->set_setups(-1); }, "setups: -1 is outside 1..16");
  add(
      "ClustersOutOfRange", "--tool-radius 1 --clusters 99999", "--clusters: 99999 is outside 0..5000 (0 = default)",
      [](v1::PlanRequest* r) { r->mutable_options()->set_clusters(99999); },
      "clusters: 99999 is outside 0..5000 (0 = default)");
  add(
      "DirectionsOutOfRange", "--tool-radius 1 --directions 3", "--directions: 3 is outside 16..20000 (0 = default)",
      [](v1::PlanRequest* r) { r->mutable_options()->set_directions(3); },
      "directions: 3 is outside 16..20000 (0 = default)");
  add(
      "AlternativesOutOfRange", "--tool-radius 1 --alternatives 17", "--alternatives: 17 is outside 0..16",
      [](v1::PlanRequest* r) { r->mutable_options()->set_alternatives(17); }, "alternatives: 17 is outside 0..16");
  return cases;
}

TEST(ErrorCatalogue, EveryBadOptionGivesTheDocumentedCliAndServiceError) {
  absl::StatusOr<TriangleMesh> box = MakePart("box");
  ASSERT_TRUE(box.ok());
  const std::string path = WriteScratch("box.stl", SerializeStl(*box, StlEncoding::kBinary));
  TestServer server(server::ProductionBackend(), Config());
  ASSERT_TRUE(server.ok());
  for (OptionCase& c : OptionCases()) {
    SCOPED_TRACE(c.name);
    const CommandResult cli = RunCommand(Cli() + " plan " + path + " " + c.cli_args);
    EXPECT_EQ(cli.exit_code, 2);
    EXPECT_EQ(cli.err, "setup-planner plan: " + c.cli_message + "\n");
    MeshToArrays(*box, c.request.mutable_mesh()->mutable_arrays());
    const grpc::Status status = CallPlan(server, c.request);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(status.error_message(), c.service_message);
  }
}

// Request-only classes: packed arrays with NaN, bad indices or ragged lengths, a mesh over the
// face limit, and a file without a format.
TEST(ErrorCatalogue, BadMeshArraysAndLimitsGiveTheDocumentedServiceError) {
  server::ServerConfig config = Config();
  config.service.max_faces = 100;
  TestServer server(server::ProductionBackend(), config);
  ASSERT_TRUE(server.ok());
  struct Row {
    std::vector<double> coordinates;
    std::vector<int64_t> indices;
    std::string message;
  };
  const double nan = std::nan("");
  const std::vector<Row> rows = {
      {{0, 0, 0, 1, 0, 0, 0, 1, nan}, {0, 1, 2}, "mesh.arrays: vertex 2 has a coordinate that is not finite"},
      {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 3}, "mesh.arrays: triangle 0 has vertex index 3 out of range (3 vertices)"},
      {{0, 0, 0, 1, 0, 0, 0, 1, 0},
       {0, 1, -1},
       "mesh.arrays: triangle 0 has vertex index -1 out of range (3 vertices)"},
      {{0, 0, 0, 1, 0, 0, 0, 1}, {0, 1, 2}, "mesh.arrays: vertex coordinate count 8 is not a multiple of 3"},
      {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1}, "mesh.arrays: triangle index count 2 is not a multiple of 3"},
      {{0, 0, 0, 1, 0, 0, 0, 1, 0},
       std::vector<int64_t>(303, 0),
       "mesh: 101 faces exceed this server's limit of 100 (--max-faces)"},
      {{}, {}, "mesh.arrays.indices: the mesh has no triangle"},
  };
  for (const Row& row : rows) {
    SCOPED_TRACE(row.message);
    v1::PlanRequest request;
    request.mutable_tool()->set_radius(1);
    v1::MeshArrays* arrays = request.mutable_mesh()->mutable_arrays();
    for (double v : row.coordinates) arrays->add_coordinates(v);
    for (int64_t i : row.indices) arrays->add_indices(i);
    const grpc::Status status = CallPlan(server, request);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(status.error_message(), row.message);
  }
  v1::PlanRequest no_format;
  no_format.mutable_mesh()->mutable_file()->set_data("OFF\n");
  const grpc::Status status = CallPlan(server, no_format);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(status.error_message(), "mesh.file.format: the file format is not set (STL, OBJ, PLY, OFF, STEP or 3MF)");
}

TEST(ErrorCatalogue, ExpiredDeadlineIsDeadlineExceeded) {
  absl::StatusOr<TriangleMesh> box = MakePart("box");
  ASSERT_TRUE(box.ok());
  const std::string path = WriteScratch("box_deadline.stl", SerializeStl(*box, StlEncoding::kBinary));
  CommandResult cli = RunCommand(Cli() + " plan " + path + " --tool-radius 1 --timeout 1e-9");
  EXPECT_EQ(cli.exit_code, 1);
  EXPECT_EQ(cli.err, "setup-planner plan: the deadline expired before the plan finished\n");
  // A negative timeout is a mistake, not "no deadline".
  cli = RunCommand(Cli() + " plan " + path + " --tool-radius 1 --timeout -1");
  EXPECT_EQ(cli.exit_code, 2);
  EXPECT_EQ(cli.err,
            "setup-planner plan: --timeout: -1 must be a finite number of seconds >= 0 "
            "(0 = none)\n");

  TestServer server(server::ProductionBackend(), Config());
  ASSERT_TRUE(server.ok());
  v1::PlanRequest request = ArraysRequest(*box);
  request.mutable_tool()->set_radius(1);
  const grpc::Status status = CallPlan(server, request, -1.0);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  // The server is still serving afterwards.
  EXPECT_TRUE(CallPlan(server, request).ok());
}

}  // namespace
}  // namespace sp::testing
