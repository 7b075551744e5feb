#include "core/plan/plan_context.h"

#include <atomic>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp::plan_internal {

absl::StatusOr<std::vector<uint8_t>> ServeSamples(PlanContext& ctx, const Vec3& direction,
                                                  const StopToken& stop) {
  const size_t n = ctx.reachable.size();
  std::vector<uint8_t> served(n, 0);
  std::atomic<int64_t> cast{0};
  SP_RETURN_IF_ERROR(ParallelForChunks(n, 256, stop, [&](size_t begin, size_t end) {
    int64_t local = 0;
    for (size_t i = begin; i != end; ++i) {
      const int32_t s = ctx.reachable[i];
      if (Dot(direction, ctx.samples.normals[s]) < 0.0) continue;
      ++local;
      served[i] = ctx.oracle->Accessible(ctx.samples.points[s], ctx.samples.normals[s], direction);
    }
    cast += local;
  }));
  ctx.rays += cast.load();
  return served;
}

SampleScore ScoreSamples(const PlanContext& ctx, const std::vector<Vec3>& directions,
                         const SampleService& service) {
  SampleScore score;
  for (size_t i = 0; i < ctx.reachable.size(); ++i) {
    const int32_t s = ctx.reachable[i];
    double best = -1.0;
    for (size_t k = 0; k < directions.size(); ++k) {
      if (service.served[k][i]) best = std::max(best, Dot(directions[k], ctx.samples.normals[s]));
    }
    if (best < 0.0) continue;
    score.quality += ctx.samples.weights[s] * best;
    score.covered += ctx.samples.weights[s];
  }
  return score;
}

}  // namespace sp::plan_internal
