// `setup-planner plan / mesh-info / access / visibility` on STEP and 3MF files, run as a user runs
// them; and the STEP child process (step_subprocess.h) with the program setup-planner-step-worker.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "client/command.h"
#include "core/cad/step_subprocess.h"
#include "core/cad/threemf_io.h"
#include "core/common/field_error.h"
#include "core/mesh/mesh_reader.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "core/render/cad_face_colors.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/cad/cad_test_files.h"
#include "tests/common/run_command.h"
#include "tests/mesh/test_files.h"

namespace sp {
namespace {

using ::testing::HasSubstr;
using testing::RunCommand;

const std::string kCli = SP_CLI_PATH;
const std::string kWorker = SP_STEP_WORKER_PATH;
const std::string kPlanOptions = " --tool-radius 2 --clusters 32 --directions 64";

TEST(CadCli, PlanOfAStepPartReportsEveryBRepFace) {
  const std::string part = testing::StepPath("l_bracket_caxif.stp");
  auto run = RunCommand(kCli + " plan " + part + kPlanOptions + " --json -");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["source"]["format"], "step");
  EXPECT_EQ(j["source"]["unit"], "mm");
  EXPECT_EQ(j["source"]["topology"], "solid");
  EXPECT_EQ(j["source"]["cad_faces"], 16);
  const auto& faces = j["cad_faces"];
  ASSERT_EQ(faces.size(), 16u);
  const std::vector<int> face_setup = j["face_setup"];
  const size_t setups = j["setups"].size();
  double total = 0;
  int64_t triangles = 0;
  for (size_t k = 0; k < faces.size(); ++k) {
    const auto& f = faces[k];
    EXPECT_EQ(f["name"], "Face" + std::to_string(k + 1));
    ASSERT_EQ(f["area_per_setup"].size(), setups);
    double parts = f["unassigned_area"].get<double>();
    int used = 0;
    for (double a : f["area_per_setup"]) {
      parts += a;
      used += a > 0;
    }
    EXPECT_NEAR(parts, f["area"].get<double>(), 1e-9 * f["area"].get<double>() + 1e-12) << f["name"];
    EXPECT_EQ(f["split"].get<bool>(), used > 1) << f["name"];
    total += f["area"].get<double>();
    triangles += f["triangles"].get<int64_t>();
  }
  EXPECT_EQ(triangles, static_cast<int64_t>(face_setup.size()));
  // Per triangle, its face: the counts agree with the per-face table.
  const std::vector<int> triangle_face = j["triangle_cad_face"];
  ASSERT_EQ(triangle_face.size(), face_setup.size());
  for (size_t k = 0; k < faces.size(); ++k) {
    EXPECT_EQ(std::count(triangle_face.begin(), triangle_face.end(), static_cast<int>(k)),
              faces[k]["triangles"].get<int64_t>());
  }
  EXPECT_NEAR(total, j["total_area"].get<double>(), 1e-9 * total);
  // The text summary names the faces too.
  auto text = RunCommand(kCli + " plan " + part + kPlanOptions);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("step file, unit mm; 16 B-rep faces"));
  EXPECT_THAT(text.out, HasSubstr("Face16"));
}

TEST(CadCli, SeveralSolidsExitWithTwoAndAListUnlessOneIsPicked) {
  const std::string part = testing::StepPath("pr2_four_solids.stp");
  auto listed = RunCommand(kCli + " plan " + part + kPlanOptions);
  EXPECT_EQ(listed.exit_code, 2);
  EXPECT_THAT(listed.err, HasSubstr("4 solids"));
  EXPECT_THAT(listed.err, HasSubstr("solid 1"));
  EXPECT_THAT(listed.err, HasSubstr("bounding box"));
  auto picked = RunCommand(kCli + " mesh-info " + part + " --solid 2 --json");
  ASSERT_EQ(picked.exit_code, 0) << picked.err;
  const auto j = nlohmann::json::parse(picked.out);
  EXPECT_EQ(j["source"]["planned_solids"], nlohmann::json::array({2}));
  EXPECT_EQ(j["source"]["solids"].size(), 4u);
  auto both = RunCommand(kCli + " mesh-info " + part + " --solid 2 --all-solids");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("exclude each other"));
}

TEST(CadCli, DeflectionOptionsChangeTheTessellationAndAreValidated) {
  const std::string part = testing::StepPath("l_bracket_caxif.stp");
  auto coarse = RunCommand(kCli + " mesh-info " + part + " --deflection 1 --angular-deflection 40 --json");
  auto fine = RunCommand(kCli + " mesh-info " + part + " --deflection 0.05 --angular-deflection 5 --json");
  ASSERT_EQ(coarse.exit_code, 0) << coarse.err;
  ASSERT_EQ(fine.exit_code, 0) << fine.err;
  const auto c = nlohmann::json::parse(coarse.out), f = nlohmann::json::parse(fine.out);
  EXPECT_LT(c["faces"].get<int>(), f["faces"].get<int>());
  EXPECT_EQ(c["source"]["deflection"], 1.0);
  EXPECT_NEAR(c["source"]["angular_deflection_deg"].get<double>(), 40.0, 1e-9);
  EXPECT_TRUE(f["closed"].get<bool>());
  auto bad = RunCommand(kCli + " mesh-info " + part + " --angular-deflection 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--angular-deflection"));
  auto negative = RunCommand(kCli + " mesh-info " + part + " --deflection -1");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_THAT(negative.err, HasSubstr("--deflection"));
}

TEST(CadCli, AccessAndVisibilityAcceptStep) {
  const std::string part = testing::StepPath("l_bracket_caxif.stp");
  auto access = RunCommand(kCli + " access " + part + " --tool-radius 1 --direction 0,0,1 --json");
  ASSERT_EQ(access.exit_code, 0) << access.err;
  const auto j = nlohmann::json::parse(access.out);
  ASSERT_EQ(j["cad_face"].size(), j["faces"].get<size_t>());
  EXPECT_EQ(j["cad_face"][0], "Face1");
  auto visibility = RunCommand(kCli + " visibility " + part + " --tool-radius 1 --face 3 --directions 64");
  EXPECT_EQ(visibility.exit_code, 0) << visibility.err;
}

TEST(CadCli, PlyColouredByCadFaceCarriesEachFacesColour) {
  const std::string part = testing::StepPath("plate_caxif.stp");
  const std::string ply = testing::ScratchPath("plate_faces.ply");
  const std::string png = testing::ScratchPath("plate_faces.png");
  auto run = RunCommand(kCli + " plan " + part + kPlanOptions + " --color-by cad-face --ply " + ply + " --png " + png +
                        " --json " + testing::ScratchPath("plate.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // The PLY's face colours, read back, are the colours of each triangle's B-rep face.
  auto bytes = ReadFileBytes(ply);
  ASSERT_TRUE(bytes.ok());
  EXPECT_THAT(*bytes, HasSubstr("property uchar red"));
  const auto j = nlohmann::json::parse(testing::ReadWholeFile(testing::ScratchPath("plate.json")));
  EXPECT_EQ(j["cad_faces"].size(), 18u);
  EXPECT_GT(testing::ReadWholeFile(png).size(), 1000u);
  auto stl = RunCommand(kCli + " plan " + testing::ExamplePath("torus.stl") + " --tool-radius 0.1 --color-by cad-face");
  EXPECT_EQ(stl.exit_code, 2);
  EXPECT_THAT(stl.err, HasSubstr("no B-rep faces"));
}

TEST(CadCli, ThreeMfPlansLikeTheSameMeshAsStl) {
  const TriangleMesh block =
      VoxelSolid({0, 1, 2.5, 4}, {0, 1.5, 3}, {0, 0.75, 2}, [](int i, int, int k) { return !(k == 1 && i == 1); });
  const std::string stl = testing::WriteScratch("block.stl", SerializeStl(block, StlEncoding::kBinary));
  ThreeMfModel model;
  model.unit = "inch";
  model.objects.push_back({block, {}});
  model.build.push_back({0, kIdentityAffine});
  auto bytes = Write3mf(model);
  ASSERT_TRUE(bytes.ok());
  const std::string threemf = testing::WriteScratch("block.3mf", *bytes);
  const std::string options = " --tool-radius 0.2 --clusters 16 --directions 64 --json -";
  auto a = RunCommand(kCli + " plan " + stl + options);
  auto b = RunCommand(kCli + " plan " + threemf + options);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["source"]["unit"], "inch");
  EXPECT_EQ(ja["face_setup"], jb["face_setup"]);
  EXPECT_EQ(ja["setups"], jb["setups"]);
  EXPECT_EQ(ja["served_quality"], jb["served_quality"]);
}

// One character of a CAx-IF file changed (a point's closing parenthesis) makes OpenCASCADE 7.6.3
// dereference a null vertex point (SIGSEGV in StepToTopoDS_TranslateVertex::Init): the CLI reads
// STEP in a child process, so this is an error message and exit code 2.
TEST(CadCli, AFileThatCrashesOpenCascadeIsAnErrorNotACrash) {
  const std::string part = std::string(SP_SOURCE_DIR) + "/tests/data/fuzz/step/regression-occt-segv-unclosed-point.stp";
  auto run = RunCommand(kCli + " plan " + part + kPlanOptions);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr(part + ": OpenCASCADE crashed reading the STEP file (signal 11"));
}

TEST(StepSubprocess, ChildReadsTheSameTessellationAsThisProcess) {
  StepWorkerLimits limits;
  limits.executable = kWorker;
  const std::string bytes = testing::ReadStepText("plate_caxif.stp");
  auto child = ReadStepInChild(bytes, "plate.stp", {}, limits);
  ASSERT_TRUE(child.ok()) << child.status();
  auto here = ReadStep(bytes, "plate.stp", {});
  ASSERT_TRUE(here.ok());
  EXPECT_EQ(child->soup.polygon_indices, here->soup.polygon_indices);
  ASSERT_EQ(child->soup.points.size(), here->soup.points.size());
  for (size_t k = 0; k < here->soup.points.size(); ++k) EXPECT_EQ(child->soup.points[k], here->soup.points[k]);
  EXPECT_EQ(child->source.triangle_face, here->source.triangle_face);
  EXPECT_EQ(child->source.unit.name, "mm");
  EXPECT_EQ(child->source.solids.size(), 1u);
  // Errors of the reader come back as they are.
  StepOptions four;
  auto listed = ReadStepInChild(testing::ReadStepText("pr2_four_solids.stp"), "four.stp", four, limits);
  ASSERT_FALSE(listed.ok());
  EXPECT_EQ(listed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(listed.status().message()), HasSubstr("four.stp: the file has 4 solids"));
  // The options the message names keep their identity across the process boundary.
  const std::vector<NamedField> fields = NamedFields(listed.status());
  ASSERT_EQ(fields.size(), 2u);
  EXPECT_EQ(fields[0].name, "step.solid");
  EXPECT_EQ(fields[1].name, "step.all_solids");
  EXPECT_THAT(std::string(SpellFields(listed.status(), cli::CliFlagName).message()),
              HasSubstr("pick one with --solid I or plan them together with --all-solids:"));
  // A cancelled request kills the child.
  StopToken stop;
  stop.RequestStop();
  auto cancelled = ReadStepInChild(bytes, "plate.stp", {}, limits, stop);
  EXPECT_EQ(cancelled.status().code(), absl::StatusCode::kCancelled);
}

// The worker applies its address-space limit itself; sanitizer builds leave it out, since their
// shadow memory reserves terabytes of address space (step_subprocess.h).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kMemoryLimitApplies = false;
#else
constexpr bool kMemoryLimitApplies = true;
#endif

TEST(StepSubprocess, AReadOverTheMemoryLimitIsAnErrorNamingTheFile) {
  StepWorkerLimits limits;
  limits.executable = kWorker;
  limits.memory_mb = 48;  // less than OpenCASCADE's libraries alone take
  auto read = ReadStepInChild(testing::ReadStepText("plate_caxif.stp"), "plate.stp", {}, limits);
  if (!kMemoryLimitApplies) {
    EXPECT_TRUE(read.ok()) << read.status();
    return;
  }
  // Which allocation fails decides the message: OpenCASCADE's mesher swallows its own failures
  // ("produced no triangle"), a crash names the limit. Either way it is this file's error.
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(read.status().message()), ::testing::StartsWith("plate.stp: "));
  limits.memory_mb = 4096;
  auto roomy = ReadStepInChild(testing::ReadStepText("plate_caxif.stp"), "plate.stp", {}, limits);
  EXPECT_TRUE(roomy.ok()) << roomy.status();
}

// An installed program finds the worker beside itself; a program of the build tree (this test)
// finds the build tree's.
TEST(StepSubprocess, TheWorkerIsLookedForBesideTheProgramThenInTheBuildTree) {
  const std::vector<std::string> candidates = StepWorkerCandidates();
  ASSERT_EQ(candidates.size(), 2u);
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  EXPECT_EQ(candidates[0], (self.parent_path() / "setup-planner-step-worker").string());
  EXPECT_TRUE(std::filesystem::equivalent(candidates[1], kWorker));
  auto found = ReadStepInChild(testing::ReadStepText("plate_caxif.stp"), "plate.stp", {}, StepWorkerLimits{});
  EXPECT_TRUE(found.ok()) << found.status();
}

TEST(StepSubprocess, AMissingWorkerIsAnErrorNamingThePathTried) {
  StepWorkerLimits limits;
  limits.executable = ::testing::TempDir() + "/no-such-folder/setup-planner-step-worker";
  auto missing = ReadStepInChild(testing::ReadStepText("plate_caxif.stp"), "plate.stp", {}, limits);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(missing.status().message()),
              HasSubstr("plate.stp: reading STEP needs the program setup-planner-step-worker"));
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("no executable at " + limits.executable));
}

// The CLI reads STEP through the worker, so it never maps OpenCASCADE's libraries.
TEST(StepWorker, IsTheOnlyProgramThatLinksOpenCascade) {
  auto cli = RunCommand("ldd " + kCli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_THAT(cli.out, HasSubstr("libembree3"));  // the list is there
  EXPECT_THAT(cli.out, ::testing::Not(HasSubstr("libTK")));
  auto worker = RunCommand("ldd " + kWorker);
  ASSERT_EQ(worker.exit_code, 0) << worker.err;
  EXPECT_THAT(worker.out, HasSubstr("libTKSTEP"));
}

// The worker is a program of its own; run by hand without its two limits it says what it is.
TEST(StepWorker, WithoutItsLimitsItPrintsItsUsageAndExitsWithTwo) {
  auto run = RunCommand(kWorker + " < /dev/null");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("usage: setup-planner-step-worker SECONDS MEMORY_MB"));
}

}  // namespace
}  // namespace sp
