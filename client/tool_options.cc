#include "client/tool_options.h"

#include "core/common/status_macros.h"

namespace sp::cli {

const std::set<std::string>& ToolOptionsWithValue() {
  static const std::set<std::string> names{"tool-radius", "tool-length", "holder-radius"};
  return names;
}

absl::StatusOr<ToolSpec> ParseToolOptions(const Args& args) {
  if (!args.Has("tool-radius")) return absl::InvalidArgumentError("--tool-radius is required");
  ToolSpec tool;
  SP_ASSIGN_OR_RETURN(tool.radius, args.GetDouble("tool-radius", 0.0));
  SP_ASSIGN_OR_RETURN(tool.length, args.GetDouble("tool-length", 0.0));
  SP_ASSIGN_OR_RETURN(tool.holder_radius, args.GetDouble("holder-radius", 0.0));
  return tool;
}

}  // namespace sp::cli
