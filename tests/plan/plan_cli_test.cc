// `setup-planner plan` as a user runs it.
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/common/run_command.h"

namespace sp {
namespace {

using ::testing::HasSubstr;
using testing::ReadWholeFile;
using testing::RunCommand;

const std::string kCli = SP_CLI_PATH;
const std::string kDir = SP_BINARY_DIR;

std::string Generated(const std::string& part) {
  const std::string path = kDir + "/plan_cli_" + part + ".stl";
  const auto gen = RunCommand(kCli + " generate " + part + " " + path);
  EXPECT_EQ(gen.exit_code, 0) << gen.err;
  return path;
}

nlohmann::json WithoutTimings(nlohmann::json j) {
  j["stats"].erase("timings_s");
  return j;
}

TEST(PlanCli, JsonPlyAndPngAreWrittenAndTheSummaryIsReadable) {
  const std::string part = Generated("pocket_box");
  const std::string json = kDir + "/plan_cli.json", ply = kDir + "/plan_cli.ply", png = kDir + "/plan_cli.png";
  const auto run = RunCommand(kCli + " plan " + part + " --tool-radius 2 --stepover 0.5 --json " + json + " --ply " +
                              ply + " --png " + png);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("setup 1  direction"));
  EXPECT_THAT(run.out, HasSubstr("coverage"));
  const auto j = nlohmann::json::parse(ReadWholeFile(json));
  ASSERT_EQ(j["setups"].size(), 2u);
  EXPECT_EQ(j["setups"][0]["direction"].size(), 3u);
  EXPECT_EQ(j["face_setup"].size(), j["stats"]["faces"].get<size_t>());
  EXPECT_EQ(j["face_scallop_height"].size(), j["face_setup"].size());
  EXPECT_GT(j["coverage"].get<double>(), 0.5);
  EXPECT_LE(j["coverage"].get<double>(), 1.0);
  EXPECT_EQ(ReadWholeFile(png).substr(1, 3), "PNG");
  const auto info = RunCommand(kCli + " mesh-info " + ply + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["faces"], j["stats"]["faces"]);
}

TEST(PlanCli, JsonToStdoutIsExactlyOneObjectAndRepeatsForTheSameSeed) {
  const std::string part = Generated("overhang");
  const auto a = RunCommand(kCli + " plan " + part + " --tool-radius 1 --seed 7 --json -");
  const auto b = RunCommand(kCli + " plan " + part + " --tool-radius 1 --seed 7 --json -");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(WithoutTimings(nlohmann::json::parse(a.out)), WithoutTimings(nlohmann::json::parse(b.out)));
}

TEST(PlanCli, AutoSetupsAndAlternativesAreInTheJsonAndTheSummary) {
  const std::string part = Generated("overhang");
  const auto run = RunCommand(kCli + " plan " + part + " --tool-radius 1 --setups auto --alternatives 3 --json -");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["auto_setups"].get<bool>());
  ASSERT_GE(j["alternatives"].size(), 1u);
  EXPECT_LE(j["alternatives"].size(), 3u);
  EXPECT_EQ(j["alternatives"][0]["coverage"], j["coverage"]);
  EXPECT_EQ(j["alternatives"][0]["directions"].size(), j["setups"].size());
  for (const auto& s : j["setups"]) {
    EXPECT_EQ(s["nearest_axis"].get<std::string>().size(), 2u);
    EXPECT_GE(s["axis_angle_deg"].get<double>(), 0.0);
    EXPECT_LE(s["axis_angle_deg"].get<double>(), 54.8);  // at most the cube diagonal's angle
    EXPECT_EQ(s["exclusive_faces"].size(), s["exclusive_face_count"].get<size_t>());
  }
  EXPECT_GE(j["coverage"].get<double>() + 0.0025, j["reachable_area"].get<double>() / j["total_area"].get<double>());
  const auto text = RunCommand(kCli + " plan " + part + " --tool-radius 1 --setups auto --alternatives 2");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("nearest part axis"));
  EXPECT_THAT(text.out, HasSubstr("no other setup reaches"));
  EXPECT_THAT(text.out, HasSubstr("plan 1: coverage"));
}

TEST(PlanCli, BadOptionsExitTwoNamingTheOption) {
  const std::string part = Generated("box");
  const std::pair<std::string, std::string> cases[] = {
      {"", "--tool-radius is required"},
      {"--tool-radius -1", "--tool-radius: must be a finite number >= 0"},
      {"--tool-radius 1 --setups 0", "--setups: 0 is outside 1..16"},
      {"--tool-radius 1 --setups many", "--setups"},
      {"--tool-radius 1 --alternatives -1", "--alternatives: -1 is outside 0..16"},
      {"--tool-radius 1 --directions 2", "--directions: 2 is outside"},
      {"--tool-radius 1 --cluster-method fuzzy", "--cluster-method"},
      {"--tool-radius 1 --algorithm magic", "--algorithm"},
      {"--tool-radius abc", "--tool-radius"},
      {"--tool-radius 0 --stepover 1", "--stepover: a scallop height needs --tool-radius > 0"},
  };
  for (const auto& [flags, message] : cases) {
    const auto run = RunCommand(kCli + " plan " + part + " " + flags);
    EXPECT_EQ(run.exit_code, 2) << flags;
    EXPECT_THAT(run.err, HasSubstr(message)) << flags;
  }
  const auto missing = RunCommand(kCli + " plan /nonexistent.obj --tool-radius 1");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent.obj"));
}

}  // namespace
}  // namespace sp
