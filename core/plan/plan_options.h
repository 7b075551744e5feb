// Stage 0 of the plan: the option limits and their one validation. The CLI, the server and the
// pipeline all call ValidatePlanOptions; nothing else checks these ranges.
#ifndef SETUP_PLANNER_CORE_PLAN_PLAN_OPTIONS_H_
#define SETUP_PLANNER_CORE_PLAN_PLAN_OPTIONS_H_

#include <cstdint>

#include "absl/status/status.h"
#include "core/common/angles.h"
#include "core/mesh/load_mesh.h"
#include "core/plan/setup_plan.h"

namespace sp {

// Defaults and limits (docs/USAGE.md explains how the defaults were measured).
inline constexpr int kDefaultClusters = 64;         // m (docs/PERFORMANCE.md, "Choosing m")
inline constexpr int kDefaultDirections = 256;      // D
inline constexpr int64_t kAutoSampleLimit = 20000;  // W: centroids up to this many faces, else W
inline constexpr int kMaxSetups = 16;
inline constexpr int kMaxAlternatives = 16;
inline constexpr int kMaxClusters = 5000;
inline constexpr int kMinDirections = 16;
inline constexpr int kMaxDirections = 20000;
inline constexpr int kMaxSamples = 5000000;
inline constexpr double kMaxToolRadiusPerDiagonal = 100.0;

// The ranking of plans (docs/MHP.md, "What the planner optimises"): coverage within
// kCoverageTolerance of the part's area of the best, then Q within kQualityTolerance (relative)
// of the best among those, then the most frame directions. Two plans are distinct when some
// direction of one is more than kDistinctPlanAngle from every direction of the other under the
// best matching.
inline constexpr double kCoverageTolerance = 0.0025;
inline constexpr double kQualityTolerance = 0.01;
inline constexpr double kDistinctPlanAngle = 10.0 * kDegToRad;

int EffectiveClusters(const PlanOptions& options);
int EffectiveDirections(const PlanOptions& options);

// InvalidArgument naming the field ("tool.radius", "setups", ...) when an option is out of
// range, whatever the mesh. The CLI calls it before reading the mesh.
absl::Status ValidatePlanOptions(const PlanOptions& options);
// The above, plus the limits relative to `mesh` (tool radius against the bounding-box diagonal)
// and a mesh with at least one valid face.
absl::Status ValidatePlanOptions(const PlanOptions& options, const LoadedMesh& mesh);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_PLAN_PLAN_OPTIONS_H_
