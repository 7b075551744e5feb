#include "core/plan/plan_options.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/common/field_error.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

absl::Status Bad(const std::string& field, const std::string& why) { return FieldError(field, why); }

}  // namespace

int EffectiveClusters(const PlanOptions& o) { return o.clusters > 0 ? o.clusters : kDefaultClusters; }
int EffectiveDirections(const PlanOptions& o) { return o.directions > 0 ? o.directions : kDefaultDirections; }

absl::Status ValidatePlanOptions(const PlanOptions& o) {
  SP_RETURN_IF_ERROR(ValidateToolSpec(o.tool));
  if (!o.auto_setups && (o.setups < 1 || o.setups > kMaxSetups))
    return Bad("setups", absl::StrCat(o.setups, " is outside 1..", kMaxSetups));
  if (o.alternatives < 0 || o.alternatives > kMaxAlternatives)
    return Bad("alternatives", absl::StrCat(o.alternatives, " is outside 0..", kMaxAlternatives));
  if (o.clusters < 0 || o.clusters > kMaxClusters)
    return Bad("clusters", absl::StrCat(o.clusters, " is outside 0..", kMaxClusters, " (0 = default)"));
  if (o.directions != 0 && (o.directions < kMinDirections || o.directions > kMaxDirections)) {
    return Bad("directions",
               absl::StrCat(o.directions, " is outside ", kMinDirections, "..", kMaxDirections, " (0 = default)"));
  }
  if (o.samples < 0 || o.samples > kMaxSamples)
    return Bad("samples", absl::StrCat(o.samples, " is outside 0..", kMaxSamples, " (0 = auto)"));
  if (!std::isfinite(o.stepover) || o.stepover < 0) return Bad("stepover", "must be a finite number >= 0");
  if (o.stepover > 0 && o.tool.radius == 0) {
    return FieldMessage()
        .Field("stepover")
        .Text(": a scallop height needs ")
        .Field("tool.radius")
        .Text(" > 0")
        .Status();
  }
  return absl::OkStatus();
}

absl::Status ValidatePlanOptions(const PlanOptions& o, const LoadedMesh& mesh) {
  SP_RETURN_IF_ERROR(ValidatePlanOptions(o));
  const double diagonal = mesh.report.bbox_diagonal;
  if (o.tool.radius > kMaxToolRadiusPerDiagonal * diagonal) {
    return Bad("tool.radius", absl::StrCat(o.tool.radius, " is more than ", kMaxToolRadiusPerDiagonal,
                                           " times the part's bounding-box diagonal (", diagonal, ")"));
  }
  if (mesh.report.face_count == 0) return absl::InvalidArgumentError("mesh: no faces");
  const auto valid = ValidFaceMask(mesh.report);
  if (std::none_of(valid.begin(), valid.end(), [](bool v) { return v; })) {
    return absl::InvalidArgumentError("mesh: every face is degenerate or a duplicate");
  }
  return absl::OkStatus();
}

}  // namespace sp
