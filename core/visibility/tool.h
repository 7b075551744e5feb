// The cutting tool of the accessibility definition (docs/ACCESSIBILITY.md): a ball-end mill with a
// cylindrical shank of the same radius and an optional holder. Used by core/visibility (the
// configuration-space scenes) and carried in core/plan's PlanOptions. Tang & Liu 2005, §3.2,
// footnote 3: "the size of the tool ... need also be considered".
#ifndef SETUP_PLANNER_CORE_VISIBILITY_TOOL_H_
#define SETUP_PLANNER_CORE_VISIBILITY_TOOL_H_

#include "absl/status/status.h"

namespace sp {

struct ToolSpec {
  double radius = 0.0;         // ball-end radius r >= 0 (0 = line of sight)
  double length = 0.0;         // cutting length L from the ball centre; 0 = infinitely long
  double holder_radius = 0.0;  // holder radius beyond L; 0 = no holder (only with length > 0)
};

// The one check of a tool's fields (AccessibilityOracle::Build and ValidatePlanOptions call it):
// InvalidArgument naming the field ("tool.radius: ...") for a negative or non-finite value, or a
// holder without a length.
absl::Status ValidateToolSpec(const ToolSpec& tool);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_VISIBILITY_TOOL_H_
