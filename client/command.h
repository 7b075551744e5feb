// The subcommands of `setup-planner`. Each returns the process exit code:
// 0 success, 2 bad input or usage (the message names the file, field or option), 1 other failure.
#ifndef SETUP_PLANNER_CLIENT_COMMAND_H_
#define SETUP_PLANNER_CLIENT_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/status.h"

namespace sp::cli {

using CommandArgs = std::vector<std::string>;

int RunMeshInfo(const CommandArgs& args);
int RunGenerate(const CommandArgs& args);
int RunPlan(const CommandArgs& args);
int RunMhp(const CommandArgs& args);
int RunHealth(const CommandArgs& args);
int RunAccess(const CommandArgs& args);
int RunVisibility(const CommandArgs& args);

// Prints "setup-planner <command>: <message>" to stderr and returns the exit code for `status`.
int ReportError(const std::string& command, const absl::Status& status);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_COMMAND_H_
