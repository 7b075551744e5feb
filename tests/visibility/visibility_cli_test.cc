// `setup-planner access` and `setup-planner visibility`, run as a user runs them, checked against
// the library they wrap.
#include <string>

#include "core/mesh/load_mesh.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/visibility_map.h"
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

std::string WriteOverhang() {
  PartOptions options;
  options.resolution = 2;
  auto mesh = MakePart("overhang", options);
  EXPECT_TRUE(mesh.ok());
  const std::string path = testing::ScratchPath("overhang.ply");
  EXPECT_TRUE(WriteMeshFile(path, *mesh).ok());
  return path;
}

TEST(AccessCli, JsonRowsMatchTheOracleFaceByFace) {
  const std::string path = WriteOverhang();
  auto run = RunCommand(kCli + " access " + path +
                        " --tool-radius 1 --direction 0,0,1 --direction 1,0,0.2 --direction=-1,0,0 "
                        "--json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  auto loaded = LoadMeshFile(path);
  ASSERT_TRUE(loaded.ok());
  const TriangleMesh& mesh = loaded->mesh;
  ASSERT_EQ(j["faces"].get<int64_t>(), static_cast<int64_t>(mesh.faces.size()));
  ASSERT_EQ(j["directions"].size(), 3u);
  ASSERT_EQ(j["accessible"].size(), 3u);
  EXPECT_NEAR(j["directions"][1][0].get<double>(), 1 / std::sqrt(1.04), 1e-12);
  auto oracle = AccessibilityOracle::Build(mesh, ToolSpec{1, 0, 0});
  ASSERT_TRUE(oracle.ok());
  int64_t ones = 0;
  for (int k = 0; k < 3; ++k) {
    const Vec3 d{j["directions"][k][0].get<double>(), j["directions"][k][1].get<double>(),
                 j["directions"][k][2].get<double>()};
    ASSERT_EQ(j["accessible"][k].size(), mesh.faces.size());
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      const int want = (*oracle)->Accessible(FaceCentroid(mesh, f), FaceNormal(mesh, f), d);
      EXPECT_EQ(j["accessible"][k][f].get<int>(), want) << "direction " << k << " face " << f;
      ones += want;
    }
  }
  EXPECT_GT(ones, 0);
  EXPECT_LT(ones, static_cast<int64_t>(3 * mesh.faces.size()));
}

TEST(AccessCli, ExamplePartWithWeldAndFiniteToolRuns) {
  auto run = RunCommand(kCli + " access " + testing::ExamplePath("block_featuretype.stl") +
                        " --weld-tolerance 1e-6 --tool-radius 2 --tool-length 30 "
                        "--holder-radius 8 --direction 0,0,1 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["faces"].get<int64_t>(), 3476);
  int ones = 0;
  for (const auto& a : j["accessible"][0]) ones += a.get<int>();
  EXPECT_GT(ones, 0);
  EXPECT_LT(ones, 3476);
}

TEST(AccessCli, BadUsageExitsTwoNamingTheOption) {
  const std::string path = WriteOverhang();
  auto no_radius = RunCommand(kCli + " access " + path + " --direction 0,0,1");
  EXPECT_EQ(no_radius.exit_code, 2);
  EXPECT_THAT(no_radius.err, HasSubstr("--tool-radius"));
  auto bad_direction = RunCommand(kCli + " access " + path + " --tool-radius 1 --direction 0,0,0");
  EXPECT_EQ(bad_direction.exit_code, 2);
  EXPECT_THAT(bad_direction.err, HasSubstr("--direction '0,0,0'"));
  auto negative = RunCommand(kCli + " access " + path + " --tool-radius -1 --direction 0,0,1");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_THAT(negative.err, HasSubstr("--tool-radius: must be a finite number >= 0"));
  auto missing = RunCommand(kCli + " access /nonexistent.stl --tool-radius 1 --direction 0,0,1");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent.stl"));
}

TEST(VisibilityCli, JsonMapMatchesTheLibraryAndTheConeIsConservative) {
  const std::string path = WriteOverhang();
  auto loaded = LoadMeshFile(path);
  ASSERT_TRUE(loaded.ok());
  const TriangleMesh& mesh = loaded->mesh;
  int face = -1;  // a face of the base under the slab
  for (size_t f = 0; f < mesh.faces.size() && face < 0; ++f) {
    const Vec3 c = FaceCentroid(mesh, f);
    if (FaceNormal(mesh, f).z > 0.99 && std::fabs(c.z - 10) < 1e-9 && c.x > 20) face = f;
  }
  ASSERT_GE(face, 0);
  auto run = RunCommand(kCli + " visibility " + path + " --tool-radius 1 --face " + std::to_string(face) +
                        " --directions 200 --refine 2 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["directions"].size(), 200u);
  auto oracle = AccessibilityOracle::Build(mesh, ToolSpec{1, 0, 0});
  ASSERT_TRUE(oracle.ok());
  const DirectionSet dirs(200, 6);
  int accessible = 0;
  for (int i = 0; i < 200; ++i) {
    const int want = (*oracle)->Accessible(FaceCentroid(mesh, face), FaceNormal(mesh, face), dirs.directions()[i]);
    EXPECT_EQ(j["accessible"][i].get<int>(), want) << i;
    accessible += want;
  }
  EXPECT_GT(accessible, 0);
  EXPECT_FALSE(j["cone"]["empty"].get<bool>());
  EXPECT_FALSE(j["accessible_from_nowhere"].get<bool>());
  EXPECT_GT(j["refined_directions"].size(), 0u);
  // Every blocked direction lies outside some half-space of the cone.
  for (int i = 0; i < 200; ++i) {
    if (j["accessible"][i].get<int>()) continue;
    bool outside = false;
    for (const auto& h : j["cone"]["halfspaces"]) {
      const double dot = h[0].get<double>() * dirs.directions()[i].x + h[1].get<double>() * dirs.directions()[i].y +
                         h[2].get<double>() * dirs.directions()[i].z;
      outside = outside || dot < 0;
    }
    EXPECT_TRUE(outside) << i;
  }
  auto text = RunCommand(kCli + " visibility " + path + " --tool-radius 1 --face " + std::to_string(face));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("visibility map:"));
  EXPECT_THAT(text.out, HasSubstr("cone: axis"));
  auto out_of_range = RunCommand(kCli + " visibility " + path + " --tool-radius 1 --face 999999");
  EXPECT_EQ(out_of_range.exit_code, 2);
  EXPECT_THAT(out_of_range.err, HasSubstr("--face 999999"));
}

}  // namespace
}  // namespace sp
