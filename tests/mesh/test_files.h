// Scratch files for tests: a fresh directory per test binary under the build tree.
#ifndef SETUP_PLANNER_TESTS_MESH_TEST_FILES_H_
#define SETUP_PLANNER_TESTS_MESH_TEST_FILES_H_

#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/mesh/mesh_writer.h"
#include "gtest/gtest.h"

namespace sp::testing {

inline std::string ScratchPath(const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::path(SP_BINARY_DIR) / "test_scratch" / std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return (dir / name).string();
}

inline std::string WriteScratch(const std::string& name, const std::string& bytes) {
  const std::string path = ScratchPath(name);
  EXPECT_TRUE(WriteFileBytes(path, bytes).ok()) << path;
  return path;
}

inline std::string ExamplePath(const std::string& name) { return std::string(SP_SOURCE_DIR) + "/examples/" + name; }

}  // namespace sp::testing

#endif  // SETUP_PLANNER_TESTS_MESH_TEST_FILES_H_
