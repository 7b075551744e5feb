#include "core/plan/local_refinement.h"

#include <algorithm>
#include <cmath>

#include "core/common/angles.h"
#include "core/common/margins.h"
#include "core/common/status_macros.h"

namespace sp::plan_internal {
namespace {

Vec3 Tilt(const Vec3& d, double angle, double azimuth) {
  const Vec3 u = AnyOrthogonal(d);
  const Vec3 v = Cross(d, u);
  const Vec3 t = u * std::cos(azimuth) + v * std::sin(azimuth);
  return Normalized(d * std::cos(angle) + t * std::sin(angle));
}

}  // namespace

// The six candidates of one tilt are cast together, so each sample's start ball is checked once
// per batch rather than once per candidate.
absl::StatusOr<std::vector<Vec3>> RefineDirections(const PlanScene& ctx, PlanCache& cache, std::vector<Vec3> directions,
                                                   SampleService service, const StopToken& stop, StageClock& clock) {
  constexpr int kAzimuths = 6;
  constexpr int kMaxTrials = 48;
  SampleScore best = ScoreSamples(ctx, directions, service);
  int trials = 0;
  const double steps[] = {4 * kDegToRad, 2 * kDegToRad, 1 * kDegToRad, 0.5 * kDegToRad};
  for (size_t step = 0; step < 4 && trials < kMaxTrials; ++step) {
    bool improved = true;
    while (improved && trials < kMaxTrials) {
      improved = false;
      for (size_t k = 0; k < directions.size() && trials < kMaxTrials; ++k) {
        SP_RETURN_IF_ERROR(stop.Check());
        std::vector<Vec3> candidates;
        for (int a = 0; a < kAzimuths; ++a) candidates.push_back(Tilt(directions[k], steps[step], a * kPi / 3));
        trials += kAzimuths;
        SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> served, ServeSamples(ctx, cache, candidates, stop));
        int pick = -1;
        for (int a = 0; a < kAzimuths; ++a) {
          SP_RETURN_IF_ERROR(stop.Check());
          std::vector<Vec3> trial_dirs = directions;
          trial_dirs[k] = candidates[a];
          std::swap(service.served[k], served[a]);
          const SampleScore score = ScoreSamples(ctx, trial_dirs, service);
          std::swap(service.served[k], served[a]);
          if (Improves(score.quality, best.quality) && score.covered >= best.covered) {
            best = score;
            pick = a;
          }
        }
        if (pick >= 0) {
          directions[k] = candidates[pick];
          service.served[k] = std::move(served[pick]);
          improved = true;
        }
      }
      clock.Report(std::min(1.0, trials / static_cast<double>(kMaxTrials)));
    }
  }
  return directions;
}

}  // namespace sp::plan_internal
