// Internal to core/plan: per-stage wall time into PlanStats and progress reports for the stage
// running now (the CLI's progress bar, the server's PlanEvent stream).
#ifndef SETUP_PLANNER_CORE_PLAN_STAGE_CLOCK_H_
#define SETUP_PLANNER_CORE_PLAN_STAGE_CLOCK_H_

#include <chrono>
#include <string>

#include "core/common/progress.h"
#include "core/plan/setup_plan.h"

namespace sp::plan_internal {

class StageClock {
 public:
  StageClock(PlanStats* stats, Progress* progress) : stats_(stats), progress_(progress) {}
  void Begin(const std::string& stage) {
    stage_ = stage;
    start_ = std::chrono::steady_clock::now();
    Report(0.0);
  }
  void Report(double fraction) {
    if (progress_ != nullptr) progress_->Report(stage_, fraction);
  }
  void End() {
    Report(1.0);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    stats_->timings.push_back({stage_, s});
  }

 private:
  PlanStats* stats_;
  Progress* progress_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sp::plan_internal

#endif  // SETUP_PLANNER_CORE_PLAN_STAGE_CLOCK_H_
