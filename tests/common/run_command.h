// Runs a command line in a shell and captures its exit code, stdout and stderr (for CLI tests).
#ifndef SETUP_PLANNER_TESTS_COMMON_RUN_COMMAND_H_
#define SETUP_PLANNER_TESTS_COMMON_RUN_COMMAND_H_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace sp::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `command` is passed to /bin/sh; stderr goes to a temporary file.
inline CommandResult RunCommand(const std::string& command) {
  static int counter = 0;
  const std::string err_path = "/tmp/sp_test_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  CommandResult result;
  std::FILE* pipe = ::popen((command + " 2>" + err_path).c_str(), "r");
  if (!pipe) return result;
  char buffer[65536];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.out.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.err = ReadWholeFile(err_path);
  std::remove(err_path.c_str());
  return result;
}

}  // namespace sp::testing

#endif  // SETUP_PLANNER_TESTS_COMMON_RUN_COMMAND_H_
