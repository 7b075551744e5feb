// The exact per-face table behind the reference (docs/QUALITY.md): for every candidate direction
// d_k and every valid face f, whether the tool reaches f's centroid from d_k by the project's
// exact accessibility definition (core/visibility PointAccessibility, the test `setup-planner
// access` prints) and, if it does, d_k . n_f. Faces whose rows are identical over all candidates
// are merged (their areas summed), which changes no score.
//
// Scores of a set S of directions (Tang & Liu 2005, §4, read for real parts as
// docs/QUALITY.md does): coverage = area of the faces some d in S reaches; Q = sum over faces of
// area * max over the reaching d in S of d . n (0 when none reaches).
#ifndef SETUP_PLANNER_BENCH_PLAN_FACE_REACH_TABLE_H_
#define SETUP_PLANNER_BENCH_PLAN_FACE_REACH_TABLE_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"
#include "core/visibility/accessibility_oracle.h"

namespace sp::reference {

struct FaceReachTable {
  std::vector<Vec3> directions;  // K unit candidate directions
  // score[k][u]: d_k . n of merged face group u if d_k reaches it, else -1 (kUnreached).
  std::vector<std::vector<float>> score;
  std::vector<double> area;   // U merged group areas
  double total_area = 0;      // area of the valid faces
  double reachable_area = 0;  // area reached by at least one candidate
  int64_t faces = 0;          // valid faces scored
};

inline constexpr float kUnreached = -1.0f;

struct Score {
  double coverage_area = 0;  // area reached by at least one direction of the set
  double q = 0;              // sum of area * max reaching d . n
};

// Builds the table. `valid` flags the faces to score (#F, empty = all; invalid faces count
// nowhere, as in a plan). Faces are processed in chunks of `chunk_faces` so memory stays
// O(K * (chunk + U)). Errors: InvalidArgument for no direction, a zero or non-finite direction,
// or `valid` of the wrong size.
absl::StatusOr<FaceReachTable> BuildFaceReachTable(const AccessibilityOracle& oracle, const TriangleMesh& mesh,
                                                   const std::vector<bool>& valid, const std::vector<Vec3>& directions,
                                                   int64_t chunk_faces = 32768);

// Coverage and Q of the candidate subset `set` (indices into table.directions). Sums in group
// order in double, so the result is the same on every run.
Score ScoreSet(const FaceReachTable& table, const std::vector<int>& set);

}  // namespace sp::reference

#endif  // SETUP_PLANNER_BENCH_PLAN_FACE_REACH_TABLE_H_
