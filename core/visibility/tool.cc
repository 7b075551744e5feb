#include "core/visibility/tool.h"

#include <cmath>

namespace sp {

absl::Status ValidateToolSpec(const ToolSpec& tool) {
  auto finite_nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!finite_nonneg(tool.radius)) return absl::InvalidArgumentError("tool.radius: must be a finite number >= 0");
  if (!finite_nonneg(tool.length)) {
    return absl::InvalidArgumentError("tool.length: must be a finite number >= 0 (0 = unlimited)");
  }
  if (!finite_nonneg(tool.holder_radius)) {
    return absl::InvalidArgumentError("tool.holder_radius: must be a finite number >= 0");
  }
  if (tool.holder_radius > 0 && tool.length == 0) {
    return absl::InvalidArgumentError(
        "tool.holder_radius: needs tool.length > 0 (the holder starts at the end of the tool)");
  }
  return absl::OkStatus();
}

}  // namespace sp
