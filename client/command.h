// The subcommands of `setup-planner`. Each returns the process exit code:
// 0 success, 2 bad input or usage (the message names the file, field or option), 1 other failure.
#ifndef SETUP_PLANNER_CLIENT_COMMAND_H_
#define SETUP_PLANNER_CLIENT_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace sp::cli {

using CommandArgs = std::vector<std::string>;

int RunMeshInfo(const CommandArgs& args);
int RunGenerate(const CommandArgs& args);
int RunPlan(const CommandArgs& args);
int RunMhp(const CommandArgs& args);
int RunHealth(const CommandArgs& args);
int RunAccess(const CommandArgs& args);
int RunVisibility(const CommandArgs& args);

// The CLI's flag for an option the core names (core/common/field_error.h), e.g. "step.solid" ->
// "--solid"; a name without a flag of its own is returned as it is.
std::string CliFlagName(absl::string_view core_name);

// Prints "setup-planner COMMAND: MESSAGE" on stderr, every option the message names spelled as
// the CLI's flag, and returns the exit code for `status` (2 for bad input, else 1).
int ReportError(const std::string& command, const absl::Status& status);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_COMMAND_H_
