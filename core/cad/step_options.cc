#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/cad/step_reader.h"

namespace sp {

absl::Status ValidateStepOptions(const StepOptions& options) {
  if (!std::isfinite(options.deflection) || options.deflection < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--deflection: ", options.deflection, " must be a finite length > 0 (0 = the default)"));
  }
  if (!(options.angular_deflection_deg >= kMinAngularDeflectionDeg &&
        options.angular_deflection_deg <= kMaxAngularDeflectionDeg)) {
    return absl::InvalidArgumentError(absl::StrCat("--angular-deflection: ", options.angular_deflection_deg,
                                                   " degrees is outside ", kMinAngularDeflectionDeg, "..",
                                                   kMaxAngularDeflectionDeg));
  }
  if (options.solid < 0) {
    return absl::InvalidArgumentError(absl::StrCat("--solid: ", options.solid, " must be >= 1 (0 = the only solid)"));
  }
  if (options.solid > 0 && options.all_solids) {
    return absl::InvalidArgumentError("--solid and --all-solids exclude each other");
  }
  return absl::OkStatus();
}

}  // namespace sp
