#include "core/plan/plan_context.h"

#include <atomic>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp::plan_internal {

absl::StatusOr<std::vector<std::vector<uint8_t>>> ServeSamples(PlanContext& ctx,
                                                               const std::vector<Vec3>& directions,
                                                               const StopToken& stop) {
  const size_t n = ctx.reachable.size();
  std::vector<std::vector<uint8_t>> rows(directions.size(), std::vector<uint8_t>(n, 0));
  std::atomic<int64_t> cast{0};
  SP_RETURN_IF_ERROR(ParallelForChunks(n, 256, stop, [&](size_t begin, size_t end) {
    int64_t local = 0;
    std::vector<Vec3> facing;
    std::vector<size_t> index;
    std::vector<uint8_t> reached;
    for (size_t i = begin; i != end; ++i) {
      const int32_t s = ctx.reachable[i];
      facing.clear();
      index.clear();
      for (size_t k = 0; k < directions.size(); ++k) {
        if (Dot(directions[k], ctx.samples.normals[s]) < 0.0) continue;
        facing.push_back(directions[k]);
        index.push_back(k);
      }
      if (facing.empty()) continue;
      reached.resize(facing.size());
      ctx.oracle->AccessibleDirections(ctx.samples.points[s], ctx.samples.normals[s], facing.data(),
                                       static_cast<int64_t>(facing.size()), reached.data());
      local += static_cast<int64_t>(facing.size());
      for (size_t j = 0; j < facing.size(); ++j) rows[index[j]][i] = reached[j];
    }
    cast += local;
  }));
  ctx.rays += cast.load();
  return rows;
}

absl::StatusOr<std::vector<uint8_t>> ServeSamples(PlanContext& ctx, const Vec3& direction,
                                                  const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> rows, ServeSamples(ctx, std::vector<Vec3>{direction}, stop));
  return std::move(rows[0]);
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
