// The whole pipeline (docs/ARCHITECTURE.md): Mesh -> SurfaceSamples -> GaussImage -> Accessibility
// -> Duals -> MhpSolution -> SetupPlan. Implements the seed's sections 3-5 for K = 2 and the
// recursive extension of section 6 for K > 2.
#ifndef SETUP_PLANNER_CORE_PLAN_PLAN_SETUPS_H_
#define SETUP_PLANNER_CORE_PLAN_PLAN_SETUPS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/common/progress.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/plan/setup_plan.h"

namespace sp {

// Defaults and limits (docs/USAGE.md explains how the defaults were measured).
inline constexpr int kDefaultClusters = 64;         // m (docs/PERFORMANCE.md, "Choosing m")
inline constexpr int kDefaultDirections = 256;      // D
inline constexpr int64_t kAutoSampleLimit = 20000;  // W: centroids up to this many faces, else W
inline constexpr int kMaxSetups = 16;
inline constexpr int kMaxClusters = 5000;
inline constexpr int kMinDirections = 16;
inline constexpr int kMaxDirections = 20000;
inline constexpr int kMaxSamples = 5000000;
inline constexpr double kMaxToolRadiusPerDiagonal = 100.0;

// InvalidArgument naming the option (e.g. "tool.radius", "setups") when `options` is out of range
// for `mesh` (limits are documented in docs/USAGE.md).
absl::Status ValidatePlanOptions(const PlanOptions& options, const LoadedMesh& mesh);

// Plans options.setups setups for `mesh`. Errors: InvalidArgument (options, or a mesh with no valid
// face), Cancelled / DeadlineExceeded from `stop`. `progress` may be null. Deterministic for a given
// mesh, options and seed, whatever the thread count.
absl::StatusOr<SetupPlan> PlanSetups(const LoadedMesh& mesh, const PlanOptions& options, const StopToken& stop = {},
                                     Progress* progress = nullptr);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_PLAN_PLAN_SETUPS_H_
