// The tool's flags, read the same way by every command that takes a tool (plan, access,
// visibility): --tool-radius R (required), --tool-length L, --holder-radius H. Ranges are the
// core's business (ValidateToolSpec, core/visibility/tool.h); here only what the syntax decides.
#ifndef SETUP_PLANNER_CLIENT_TOOL_OPTIONS_H_
#define SETUP_PLANNER_CLIENT_TOOL_OPTIONS_H_

#include <set>
#include <string>

#include "absl/status/statusor.h"
#include "client/args.h"
#include "core/visibility/tool.h"

namespace sp::cli {

// The tool's flags that take a value, for a command's OptionSpec.
const std::set<std::string>& ToolOptionsWithValue();

// InvalidArgument when --tool-radius is missing or a value is not a number.
absl::StatusOr<ToolSpec> ParseToolOptions(const Args& args);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_TOOL_OPTIONS_H_
