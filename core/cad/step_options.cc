#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/cad/step_reader.h"
#include "core/common/field_error.h"

namespace sp {

absl::Status ValidateStepOptions(const StepOptions& options) {
  if (!std::isfinite(options.deflection) || options.deflection < 0) {
    return FieldError("step.deflection",
                      absl::StrCat(options.deflection, " must be a finite length > 0 (0 = the default)"));
  }
  if (!(options.angular_deflection_deg >= kMinAngularDeflectionDeg &&
        options.angular_deflection_deg <= kMaxAngularDeflectionDeg)) {
    return FieldError("step.angular_deflection_deg",
                      absl::StrCat(options.angular_deflection_deg, " degrees is outside ", kMinAngularDeflectionDeg,
                                   "..", kMaxAngularDeflectionDeg));
  }
  if (options.solid < 0) {
    return FieldError("step.solid", absl::StrCat(options.solid, " must be >= 1 (0 = the only solid)"));
  }
  if (options.solid > 0 && options.all_solids) {
    return FieldMessage()
        .Field("step.solid")
        .Text(" and ")
        .Field("step.all_solids")
        .Text(" exclude each other")
        .Status();
  }
  return absl::OkStatus();
}

}  // namespace sp
