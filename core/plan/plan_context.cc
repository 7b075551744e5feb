#include "core/plan/plan_context.h"

#include "core/common/status_macros.h"
#include "core/visibility/face_access.h"

namespace sp::plan_internal {

absl::StatusOr<std::vector<std::vector<uint8_t>>> ServeSamples(const PlanScene& ctx, PlanCache& cache,
                                                               const std::vector<Vec3>& directions,
                                                               const StopToken& stop) {
  std::vector<Vec3> points, normals;
  points.reserve(ctx.reachable.size());
  normals.reserve(ctx.reachable.size());
  for (int32_t s : ctx.reachable) {
    points.push_back(ctx.samples.points[s]);
    normals.push_back(ctx.samples.normals[s]);
  }
  return PointAccessibility(*ctx.oracle, points, normals, directions, stop, &cache.rays, &cache.reachable_starts);
}

absl::StatusOr<std::vector<uint8_t>> ServeSamples(const PlanScene& ctx, PlanCache& cache, const Vec3& direction,
                                                  const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> rows,
                      ServeSamples(ctx, cache, std::vector<Vec3>{direction}, stop));
  return std::move(rows[0]);
}

SampleScore ScoreSamples(const PlanScene& ctx, const std::vector<Vec3>& directions, const SampleService& service) {
  SampleScore score;
  for (size_t i = 0; i < ctx.reachable.size(); ++i) {
    const int32_t s = ctx.reachable[i];
    // A sample served only along a grazing direction (within the accessibility tolerance below
    // its plane) is covered with quality 0.
    double best = -2.0;
    for (size_t k = 0; k < directions.size(); ++k) {
      if (service.served[k][i]) best = std::max(best, Dot(directions[k], ctx.samples.normals[s]));
    }
    if (best < -1.0) continue;
    score.quality += ctx.samples.weights[s] * std::max(0.0, best);
    score.covered += ctx.samples.weights[s];
  }
  return score;
}

}  // namespace sp::plan_internal
