// Exact per-face accessibility along a few chosen directions: the check core/plan runs on the
// setup directions the MHP stage picks (Tang & Liu 2005, §4: each face is then machined
// from one of them), and what `setup-planner access` prints. Uses the definition of
// accessibility_oracle.h at each face centroid, not the cone approximation.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_FACE_ACCESS_H_
#define SETUP_PLANNER_CORE_VISIBILITY_FACE_ACCESS_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"
#include "core/visibility/accessibility_oracle.h"

namespace sp {

// rows[k][f] = 1 if face f (at its centroid, with its unit normal) is accessible from
// directions[k]; degenerate faces (zero normal) are 0. Shape: #directions x #F. `oracle` must
// have been built from `mesh`. Parallel over faces (oneTBB), independent of scheduling.
// Errors: InvalidArgument for a zero or non-finite direction (naming its index);
// Cancelled / DeadlineExceeded from `stop`.
absl::StatusOr<std::vector<std::vector<uint8_t>>> FaceAccessibility(const AccessibilityOracle& oracle,
                                                                    const TriangleMesh& mesh,
                                                                    const std::vector<Vec3>& directions,
                                                                    const StopToken& stop = {});

// The same for given points and unit normals (#P each; a zero normal gives 0 everywhere):
// rows[k][p]. Each point's start ball is checked once and its rays to the directions with
// d . n >= 0 are traced as one stream. `*rays` (may be null) is increased by the rays traced.
// `starts` (may be null) keeps each point's start tests for later calls with the same points
// and normals: empty, it is filled (#P); of size #P, its answers are used and completed (the
// rows are the same either way).
absl::StatusOr<std::vector<std::vector<uint8_t>>> PointAccessibility(
    const AccessibilityOracle& oracle, const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
    const std::vector<Vec3>& directions, const StopToken& stop = {}, int64_t* rays = nullptr,
    std::vector<AccessStart>* starts = nullptr);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_VISIBILITY_FACE_ACCESS_H_
