#include "core/visibility/tool.h"

#include <cmath>

#include "core/common/field_error.h"

namespace sp {

absl::Status ValidateToolSpec(const ToolSpec& tool) {
  auto finite_nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!finite_nonneg(tool.radius)) return FieldError("tool.radius", "must be a finite number >= 0");
  if (!finite_nonneg(tool.length)) {
    return FieldError("tool.length", "must be a finite number >= 0 (0 = unlimited)");
  }
  if (!finite_nonneg(tool.holder_radius)) {
    return FieldError("tool.holder_radius", "must be a finite number >= 0");
  }
  if (tool.holder_radius > 0 && tool.length == 0) {
    return FieldMessage()
        .Field("tool.holder_radius")
        .Text(": needs ")
        .Field("tool.length")
        .Text(" > 0 (the holder starts at the end of the tool)")
        .Status();
  }
  return absl::OkStatus();
}

}  // namespace sp
