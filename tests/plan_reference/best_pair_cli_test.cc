// `bench/plan/best_pair` as bench/plan/quality_table.sh runs it: the best pair and a plan's
// directions in the JSON, and bad input reported with the file's name.
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string>

#include "core/cad/load_part.h"
#include "core/mesh/mesh_report.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/common/run_command.h"

namespace sp {
namespace {

using ::testing::HasSubstr;
using testing::ReadWholeFile;
using testing::RunCommand;

const std::string kTool = SP_BEST_PAIR_PATH;
const std::string kDir = SP_BINARY_DIR;

std::string Generated(const std::string& part) {
  const std::string path = kDir + "/best_pair_cli_" + part + ".stl";
  auto mesh = MakePart(part, {.resolution = 1});
  EXPECT_TRUE(mesh.ok());
  EXPECT_TRUE(WriteMeshFile(path, *mesh).ok());
  return path;
}

TEST(BestPairCli, PlanDirectionsAreScoredOnTheSameTableAsThePairs) {
  const std::string part = Generated("pocket_hole");
  const std::string plan = kDir + "/best_pair_cli_plan.json", out = kDir + "/best_pair_cli_out.json";
  // The known answer and a tilted pair, as a plan JSON's setups.
  std::ofstream(plan) << R"({"setups": [{"direction": [0, -1, 0]}, {"direction": [0, 0, 1]}]})";
  const auto run = RunCommand(kTool + " " + part + " --tool-radius 1 --candidates 40 --circle-step-deg 0 --plan " +
                              plan + " --json " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("best pair"));
  const auto j = nlohmann::json::parse(ReadWholeFile(out));
  EXPECT_EQ(j["candidates"], 46);
  EXPECT_DOUBLE_EQ(j["scored"]["coverage"].get<double>(), j["max_coverage"].get<double>());
  EXPECT_DOUBLE_EQ(j["scored"]["q"].get<double>(), j["best"]["q"].get<double>());
  EXPECT_DOUBLE_EQ(j["best"]["coverage"].get<double>(), j["reachable"].get<double>());
  EXPECT_EQ(j["best"]["axis_angles_deg"][0], 0.0);

  std::ofstream(plan) << R"({"setups": [{"direction": [0.3, 0.1, 1]}, {"direction": [0, -1, 0.2]}]})";
  const auto tilted =
      RunCommand(kTool + " " + part + " --tool-radius 1 --candidates 40 --plan " + plan + " --json " + out);
  ASSERT_EQ(tilted.exit_code, 0) << tilted.err;
  const auto t = nlohmann::json::parse(ReadWholeFile(out));
  EXPECT_LT(t["scored"]["coverage"].get<double>(), t["max_coverage"].get<double>() - 0.0025);
  EXPECT_GT(t["scored"]["axis_angles_deg"][0].get<double>(), 10.0);
}

int64_t ValidFaces(const LoadedMesh& loaded) {
  const std::vector<bool> valid = ValidFaceMask(loaded.report);
  return std::count(valid.begin(), valid.end(), true);
}

// A STEP part is read as the CLI reads it: the same triangles as core/cad's LoadPartFile with the
// CLI's defaults. The plate's holes run along Z, so +-Z reach every face.
TEST(BestPairCli, StepPartsAreScoredOnTheTrianglesThePlanUses) {
  const std::string part = std::string(SP_SOURCE_DIR) + "/tests/data/step/plate_caxif.stp";
  auto loaded = LoadPartFile(part);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const std::string out = kDir + "/best_pair_cli_step.json";
  const auto run = RunCommand(kTool + " " + part + " --tool-radius 1 --candidates 40 --json " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(ReadWholeFile(out));
  EXPECT_EQ(j["faces"].get<int64_t>(), ValidFaces(loaded->loaded));
  EXPECT_NEAR(j["best"]["coverage"].get<double>(), 1.0, 1e-12);
  const auto& d = j["best"]["directions"];
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0][2].get<double>() * d[1][2].get<double>(), -1.0);

  const std::string crash =
      std::string(SP_SOURCE_DIR) + "/tests/data/fuzz/step/regression-occt-segv-unclosed-point.stp";
  const auto crashed = RunCommand(kTool + " " + crash + " --tool-radius 1");
  EXPECT_EQ(crashed.exit_code, 1);
  EXPECT_THAT(crashed.err, HasSubstr("regression-occt-segv-unclosed-point.stp"));
}

// A file of several solids is an error unless --all-solids, which judges them as one part.
TEST(BestPairCli, AllSolidsJudgesAMultiSolidStepFileAsOnePart) {
  const std::string part = std::string(SP_SOURCE_DIR) + "/tests/data/step/pr2_four_solids.stp";
  const auto one = RunCommand(kTool + " " + part + " --tool-radius 2");
  EXPECT_EQ(one.exit_code, 1);
  EXPECT_THAT(one.err, HasSubstr("--all-solids"));
  PartLoadOptions options;
  options.step.all_solids = true;
  auto loaded = LoadPartFile(part, options);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const std::string out = kDir + "/best_pair_cli_solids.json";
  const auto all = RunCommand(kTool + " " + part + " --all-solids --tool-radius 2 --candidates 40 --json " + out);
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(nlohmann::json::parse(ReadWholeFile(out))["faces"].get<int64_t>(), ValidFaces(loaded->loaded));
}

TEST(BestPairCli, BadInputIsReportedWithItsName) {
  const auto missing = RunCommand(kTool + " " + kDir + "/no_such_part.stl --tool-radius 1");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("no_such_part.stl"));
  const std::string part = Generated("double_pocket");
  const auto no_radius = RunCommand(kTool + " " + part);
  EXPECT_EQ(no_radius.exit_code, 1);
  EXPECT_THAT(no_radius.err, HasSubstr("--tool-radius"));
  const std::string plan = kDir + "/best_pair_cli_bad_plan.json";
  std::ofstream(plan) << R"({"setups": [{"direction": [0, 0, 0]}]})";
  const auto zero = RunCommand(kTool + " " + part + " --tool-radius 1 --plan " + plan);
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_THAT(zero.err, HasSubstr("best_pair_cli_bad_plan.json: setup 0"));
  std::ofstream(plan) << "not json";
  const auto garbage = RunCommand(kTool + " " + part + " --tool-radius 1 --plan " + plan);
  EXPECT_EQ(garbage.exit_code, 1);
  EXPECT_THAT(garbage.err, HasSubstr("not a plan JSON"));
  const auto bad_step = RunCommand(kTool + " " + part + " --tool-radius 1 --circle-step-deg 0.1");
  EXPECT_EQ(bad_step.exit_code, 1);
  EXPECT_THAT(bad_step.err, HasSubstr("--circle-step-deg"));
  const auto bad_direction = RunCommand(kTool + " " + part + " --tool-radius 1 --direction 1,2");
  EXPECT_EQ(bad_direction.exit_code, 1);
  EXPECT_THAT(bad_direction.err, HasSubstr("--direction '1,2'"));
}

}  // namespace
}  // namespace sp
