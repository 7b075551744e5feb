// `setup-planner mesh-info` and `generate`, run as a user runs them.
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/common/run_command.h"
#include "tests/mesh/test_files.h"

namespace sp {
namespace {

using ::testing::HasSubstr;
using testing::RunCommand;

const std::string kCli = SP_CLI_PATH;

TEST(MeshCli, GeneratedBoxReportsItsAreaAndVolumeAsJson) {
  const std::string path = testing::ScratchPath("box.ply");
  auto gen = RunCommand(kCli + " generate box " + path);
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  auto info = RunCommand(kCli + " mesh-info " + path + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_NEAR(j["surface_area"].get<double>(), 5200, 1e-9);
  EXPECT_NEAR(j["signed_volume"].get<double>(), 24000, 1e-9);
  EXPECT_TRUE(j["closed"].get<bool>());
  EXPECT_EQ(j["file"].get<std::string>(), path);
}

TEST(MeshCli, WeldToleranceOptionClosesTheExamplePart) {
  const std::string part = testing::ExamplePath("block_featuretype.stl");
  auto raw = RunCommand(kCli + " mesh-info " + part + " --json");
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  EXPECT_FALSE(nlohmann::json::parse(raw.out)["closed"].get<bool>());
  auto welded = RunCommand(kCli + " mesh-info " + part + " --weld-tolerance 1e-6 --json");
  ASSERT_EQ(welded.exit_code, 0) << welded.err;
  EXPECT_TRUE(nlohmann::json::parse(welded.out)["closed"].get<bool>());
}

TEST(MeshCli, HumanReadableReportMentionsTheRepair) {
  auto info = RunCommand(kCli + " mesh-info " + testing::ExamplePath("fandisk.obj"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_THAT(info.out, HasSubstr("faces 5750"));
  EXPECT_THAT(info.out, HasSubstr("closed        yes"));
}

TEST(MeshCli, BadInputExitsTwoWithTheFileAndReason) {
  auto missing = RunCommand(kCli + " mesh-info /nonexistent.stl");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent.stl: no such file"));
  const std::string bad = testing::WriteScratch("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  auto out_of_range = RunCommand(kCli + " mesh-info " + bad);
  EXPECT_EQ(out_of_range.exit_code, 2);
  EXPECT_THAT(out_of_range.err, HasSubstr("bad.obj: line 4: vertex index 9 is out of range"));
  auto bad_option = RunCommand(kCli + " mesh-info " + bad + " --weld-tolerance abc");
  EXPECT_EQ(bad_option.exit_code, 2);
  EXPECT_THAT(bad_option.err, HasSubstr("--weld-tolerance"));
  auto unknown = RunCommand(kCli + " mesh-info " + bad + " --bogus");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown option --bogus"));
  auto no_command = RunCommand(kCli + " frobnicate");
  EXPECT_EQ(no_command.exit_code, 2);
}

}  // namespace
}  // namespace sp
