// core/plugin: finding and opening plugins; and that a program opens the CAD readers plugin (and
// so maps OpenCASCADE and lib3mf) only when it reads or writes STEP or 3MF.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/cad/load_part.h"
#include "core/cad/threemf_io.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "core/plugin/plugin_loader.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/cad/cad_test_files.h"
#include "tests/common/run_command.h"

namespace sp {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The shared objects this process has mapped.
std::string Maps() {
  std::ifstream in("/proc/self/maps");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PluginEntry, FindsAnExportedEntryAndCachesIt) {
  auto first = PluginEntry("plugin-test-fixture.so", "sp_fixture_entry", "the test");
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(reinterpret_cast<int (*)()>(*first)(), 42);
  auto second = PluginEntry("plugin-test-fixture.so", "sp_fixture_entry", "the test");
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(*first, *second);
}

TEST(PluginEntry, AMissingPluginNamesEveryFolderTriedAndThePurpose) {
  auto missing = PluginEntry("no-such-plugin.so", "entry", "reading moon rock");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(missing.status().message(), HasSubstr("reading moon rock"));
  const auto folders = PluginFolders();
  ASSERT_EQ(folders.size(), 2u);
  for (const auto& folder : folders) EXPECT_THAT(missing.status().message(), HasSubstr(folder + "/no-such-plugin.so"));
  // The program's own folder comes first: an installed program uses the plugins installed with it.
  EXPECT_THAT(folders[0], HasSubstr("/tests/plugin/../lib/setup-planner"));
}

TEST(PluginEntry, AMissingEntryIsAnError) {
  auto missing = PluginEntry("plugin-test-fixture.so", "sp_no_such_entry", "the test");
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("has no entry sp_no_such_entry"));
}

TEST(PluginTable, ATableOfAnotherLayoutIsRefused) {
  struct Table {
    size_t size;
    void* call;
  };
  auto table = PluginTable<Table>("plugin-test-fixture.so", "sp_fixture_table", "the test");
  ASSERT_FALSE(table.ok());
  EXPECT_EQ(table.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(table.status().message(), HasSubstr("another build of setup-planner"));
}

// One test, in order: which libraries are mapped is a property of the whole process.
TEST(CadPlugin, OpenCascadeAndLib3mfAreMappedOnlyOnceAStepOr3mfFileIsRead) {
  const std::string stl = SerializeStl(Icosphere(1.0, 1), StlEncoding::kBinary);
  auto mesh = LoadPartBytes(stl, MeshFormat::kStl, "ball.stl");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_THAT(Maps(), Not(HasSubstr("setup-planner-cad.so")));
  EXPECT_THAT(Maps(), Not(HasSubstr("libTKernel")));
  EXPECT_THAT(Maps(), Not(HasSubstr("lib3MF")));

  ThreeMfModel model;
  model.objects.push_back({Icosphere(1.0, 1), {}});
  model.build.push_back({0, kIdentityAffine});
  auto bytes = Write3mf(model);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  auto part = LoadPartBytes(*bytes, MeshFormat::k3mf, "ball.3mf");
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->loaded.mesh.faces.size(), mesh->loaded.mesh.faces.size());
  EXPECT_THAT(Maps(), HasSubstr("setup-planner-cad.so"));
  EXPECT_THAT(Maps(), HasSubstr("lib3MF"));

  auto step = LoadPartBytes(testing::ReadStepText("plate_caxif.stp"), MeshFormat::kStep, "plate.stp");
  ASSERT_TRUE(step.ok()) << step.status();
  EXPECT_GT(step->loaded.mesh.faces.size(), 0u);
  EXPECT_THAT(Maps(), HasSubstr("libTKernel"));
}

// The CLI end to end, from the dynamic loader's own log of the files every process of the run
// opens (LD_DEBUG_OUTPUT writes one file per process: the CLI reads STEP in a child).
std::string LoaderLog(const std::string& args, int* exit_code) {
  const std::string dir = ::testing::TempDir() + "/plugin_test_ld_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto run = testing::RunCommand("LD_DEBUG=files LD_DEBUG_OUTPUT=" + dir + "/ld " SP_CLI_PATH " " + args);
  *exit_code = run.exit_code;
  std::string log = run.out + run.err;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) log += testing::ReadWholeFile(entry.path());
  std::filesystem::remove_all(dir);
  return log;
}

TEST(CliStart, APlanOfAMeshLoadsNeitherTheCadReadersNorGrpc) {
  const std::string part = std::string(SP_SOURCE_DIR) + "/examples/block_featuretype.stl";
  int exit_code = -1;
  const std::string log =
      LoaderLog("plan " + part + " --weld-tolerance 1e-6 --tool-radius 0.5 --samples 500", &exit_code);
  ASSERT_EQ(exit_code, 0) << log;
  EXPECT_THAT(log, HasSubstr("libembree3"));  // the log is there
  for (const char* library :
       {"libTK", "lib3MF", "libgrpc", "libprotobuf", "libssl", "setup-planner-cad.so", "setup-planner-remote.so"}) {
    EXPECT_THAT(log, Not(HasSubstr(library))) << library;
  }
}

TEST(CliStart, StepAnd3mfFilesAndAServerOpenTheirPlugins) {
  int exit_code = -1;
  const std::string step = LoaderLog("mesh-info " + testing::StepPath("plate_caxif.stp"), &exit_code);
  ASSERT_EQ(exit_code, 0) << step;
  EXPECT_THAT(step, HasSubstr("setup-planner-cad.so"));
  EXPECT_THAT(step, HasSubstr("libTKernel"));

  ThreeMfModel model;
  model.objects.push_back({Icosphere(1.0, 1), {}});
  model.build.push_back({0, kIdentityAffine});
  auto bytes = Write3mf(model);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  const std::string path = ::testing::TempDir() + "/plugin_test_ball.3mf";
  std::ofstream(path, std::ios::binary) << *bytes;
  const std::string threemf = LoaderLog("mesh-info " + path, &exit_code);
  EXPECT_EQ(exit_code, 0) << threemf;
  EXPECT_THAT(threemf, HasSubstr("setup-planner-cad.so"));
  EXPECT_THAT(threemf, HasSubstr("lib3MF"));
  std::remove(path.c_str());

  // Nothing listens on port 1: the plugin is opened and the call fails as Unavailable (exit 1).
  const std::string health = LoaderLog("health --server 127.0.0.1:1 --timeout 2", &exit_code);
  EXPECT_EQ(exit_code, 1) << health;
  EXPECT_THAT(health, HasSubstr("setup-planner-remote.so"));
  EXPECT_THAT(health, HasSubstr("libgrpc"));
  EXPECT_THAT(health, HasSubstr("127.0.0.1:1"));
}

}  // namespace
}  // namespace sp
