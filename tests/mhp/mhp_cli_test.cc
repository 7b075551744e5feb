// Runs the `setup-planner mhp` binary on instance files the test writes.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/mesh/test_files.h"

namespace {

struct Result {
  int exit_code;
  std::string out;
};

Result RunMhpCli(const std::string& instance_text, const std::string& flags) {
  // ctest runs the cases of this file as parallel processes: each writes in its own scratch
  // directory (per process), or one could read another's instance.
  const std::string path = sp::testing::ScratchPath("mhp_instance.json");
  const std::string err_path = sp::testing::ScratchPath("mhp_stderr.txt");
  std::ofstream(path) << instance_text;
  const std::string cmd =
      std::string(SP_BINARY_DIR) + "/client/setup-planner mhp " + path + " " + flags + " 2>" + err_path;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  std::ifstream err(err_path);
  std::string err_text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  return {WEXITSTATUS(status), out + err_text};
}

TEST(MhpCli, BoxJsonIsOneObjectWithEveryIndexOnce) {
  for (const char* algorithm : {"sweep", "brute"}) {
    const Result r = RunMhpCli(R"({"normals": [[2,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1],[0,0,-1]],
                             "duals": [null, null, null, null, null, null]})",
                               std::string("--json --algorithm ") + algorithm);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["feasible"].get<bool>());
    EXPECT_TRUE(j["proven_optimal"].get<bool>());
    EXPECT_EQ(j["stats"]["truncated_circles"].get<int>(), 0);
    EXPECT_NEAR(j["objective"].get<double>(), 2 * std::sqrt(3.0), 1e-9);
    std::vector<int> seen(6, 0);
    for (const auto& s : j["setups"]) {
      for (int i : s["members"]) ++seen[i];
    }
    EXPECT_EQ(seen, std::vector<int>(6, 1));
  }
}

TEST(MhpCli, InfeasibleInstanceExitsZeroWithReason) {
  // One normal whose dual is empty (two opposite half-spaces plus a third cutting the circle).
  const Result r = RunMhpCli(R"({"normals": [[0,0,1]], "duals": [[[0,0,1],[0,0,-1],[1,0,0],[-1,0,0],
                          [0,1,0],[0,-1,0],[1,1,1],[-1,-1,-1]]]})",
                             "--json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["feasible"].get<bool>());
  EXPECT_FALSE(j["reason"].get<std::string>().empty());
}

TEST(MhpCli, MalformedInputExitsTwoNamingTheField) {
  const struct {
    const char* text;
    const char* expect;
  } cases[] = {
      {R"({"normals": [[1,0,0],[0,0,0]]})", "normals[1]"},
      {R"({"normals": [[1,0,0]], "weights": [-1]})", "weights[0]"},
      {R"({"normals": [[1,0,0]], "weights": [1, 2]})", "weights"},
      {R"({"normals": [[1,0]]})", "normals[0]"},
      {R"({"normals": [[1,0,0]], "duals": [[[1, "a", 0]]]})", "duals[0][0]"},
      {R"({"normals": [[1,0,1e999]]})", "mhp_instance.json"},  // out of range: a parse error
      {R"({"normals": [[1,0,0]], "weights": [NaN]})", "JSON"},
      {R"({"normals": )", "JSON"},
  };
  for (const auto& c : cases) {
    const Result r = RunMhpCli(c.text, "--json");
    EXPECT_EQ(r.exit_code, 2) << c.text << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.text << "\n" << r.out;
  }
}

}  // namespace
