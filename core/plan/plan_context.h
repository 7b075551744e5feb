// Internal to core/plan: what the stages after the visibility stage share. The scene (face frames,
// samples with their maps and cones, the oracle) is made once by the visibility stage and only read
// afterwards; what the stages keep between their calls (the samples' start tests, the ray count)
// is an explicit cache beside it. Also the sample-level evaluation of a set of directions used by
// the direction search, the K-setup recursion and the local refinement.
#ifndef SETUP_PLANNER_CORE_PLAN_PLAN_CONTEXT_H_
#define SETUP_PLANNER_CORE_PLAN_PLAN_CONTEXT_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/plan/face_assignment.h"
#include "core/plan/part_frame.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/accessibility_oracle.h"
#include "core/visibility/visibility_cone.h"
#include "core/visibility/visibility_map.h"

namespace sp::plan_internal {

struct PlanScene {
  FaceFrame faces;
  PartFrame part_frame;  // ComputePartFrame(faces)
  SurfaceSamples samples;
  std::vector<VisibilityMap> maps;    // #S, over `directions`
  std::vector<VisibilityCone> cones;  // #S
  std::vector<Vec3> directions;       // the D sampled directions of the maps
  std::vector<int32_t> reachable;     // sample indices accessible from some sampled direction
  std::unique_ptr<AccessibilityOracle> oracle;
  int64_t visibility_rays = 0;  // rays the visibility maps cast
};

struct PlanCache {
  // The start tests of the scene's reachable samples (in `reachable` order), kept across
  // ServeSamples calls; filled by the first.
  std::vector<AccessStart> reachable_starts;
  int64_t rays = 0;  // rays cast after the visibility stage
};

// Which reachable samples each direction serves: served[k][i] for reachable sample i.
struct SampleService {
  std::vector<std::vector<uint8_t>> served;
};

// Accessibility of every reachable sample along `direction` (exact oracle). Errors: from `stop`.
absl::StatusOr<std::vector<uint8_t>> ServeSamples(const PlanScene& ctx, PlanCache& cache, const Vec3& direction,
                                                  const StopToken& stop);
// The same for several directions at once: rows[k][i] for directions[k]. Each sample's start
// ball is checked once for all of them (as expensive as a ray on finely tessellated parts).
absl::StatusOr<std::vector<std::vector<uint8_t>>> ServeSamples(const PlanScene& ctx, PlanCache& cache,
                                                               const std::vector<Vec3>& directions,
                                                               const StopToken& stop);

// Sample-level served quality and served weight of a set of directions.
struct SampleScore {
  double quality = 0.0;  // sum w * max over serving directions of N . n
  double covered = 0.0;  // sum w of served samples
};
SampleScore ScoreSamples(const PlanScene& ctx, const std::vector<Vec3>& directions, const SampleService& service);

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_PLAN_CONTEXT_H_
