// Cancellation inside every stage of a real plan: a cancel requested while stage S runs
// must end the plan with CANCELLED before the next stage begins. Latencies are printed, never
// asserted (bench/plan/plan_cancel_bench measures them at 1M faces for docs/PERFORMANCE.md).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/progress.h"
#include "core/common/stop_token.h"
#include "core/plan/plan_setups.h"
#include "gtest/gtest.h"
#include "tests/plan/plan_test_util.h"

namespace sp {
namespace {

using Clock = std::chrono::steady_clock;
using testing::PartMesh;

// Records the order of stages and when each began; requests a stop at the first report of
// `cancel_stage` (when `at_begin`), or lets a watcher thread wait for that stage's start.
class StageProbe : public Progress {
 public:
  StageProbe(StopToken token, std::string cancel_stage, bool at_begin)
      : token_(std::move(token)), cancel_stage_(std::move(cancel_stage)), at_begin_(at_begin) {}

  void Report(const std::string& stage, double) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stages_.empty() || stages_.back() != stage) {
      stages_.push_back(stage);
      begins_.push_back(Clock::now());
      if (stage == cancel_stage_) {
        if (at_begin_) {
          cancel_time_ = Clock::now();
          token_.RequestStop();
        }
        started_.notify_all();
      }
    }
  }
  // Blocks until `cancel_stage` has begun (or the plan ended: `done`).
  bool WaitForStage(const bool& done) {
    std::unique_lock<std::mutex> lock(mutex_);
    started_.wait_for(lock, std::chrono::seconds(120), [&] { return done || Has(cancel_stage_); });
    return Has(cancel_stage_);
  }
  void CancelNow(const bool& done) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done) return;  // the plan already returned
    cancel_time_ = Clock::now();
    cancel_stage_seen_ = stages_.back();
    token_.RequestStop();
  }
  // The stage that was running when CancelNow() requested the stop ("" if it did not).
  std::string cancelled_in() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cancel_stage_seen_;
  }
  std::vector<std::string> stages() {
    std::lock_guard<std::mutex> lock(mutex_);
    return stages_;
  }
  Clock::time_point cancel_time() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cancel_time_;
  }
  std::mutex& mutex() { return mutex_; }
  std::condition_variable& started() { return started_; }

 private:
  bool Has(const std::string& s) const { return std::find(stages_.begin(), stages_.end(), s) != stages_.end(); }
  StopToken token_;
  std::string cancel_stage_;
  bool at_begin_;
  std::mutex mutex_;
  std::condition_variable started_;
  std::vector<std::string> stages_;
  std::vector<Clock::time_point> begins_;
  Clock::time_point cancel_time_{};
  std::string cancel_stage_seen_;
};

struct Case {
  const char* part;
  int resolution;
  double radius;
  int setups;
};

// The stages a full plan of `c` reports, and their durations in seconds.
std::vector<std::pair<std::string, double>> StagesOf(const LoadedMesh& mesh, const PlanOptions& options) {
  auto plan = PlanSetups(mesh, options);
  EXPECT_TRUE(plan.ok()) << plan.status();
  std::vector<std::pair<std::string, double>> stages;
  if (plan.ok()) {
    for (const auto& t : plan->stats.timings) stages.emplace_back(t.stage, t.seconds);
  }
  return stages;
}

PlanOptions OptionsFor(const Case& c) {
  PlanOptions options;
  options.tool.radius = c.radius;
  options.setups = c.setups;
  options.auto_setups = c.setups == 0;
  return options;
}

// Two setups (sample, scene, visibility, mhp, search, refine, assign, report) and three (also
// more_setups) on a small torus, whose every stage does real work; `--setups auto` on a pocket
// box whose pockets the ball cannot finish from the first setups (also cover_leftover).
const Case kCases[] = {{"torus", 2, 1.0, 2}, {"torus", 2, 1.0, 3}, {"pocket_box", 2, 2.0, 0}};
// The stages whose loops poll the stop token while they run (the others check it at their start
// and end, which ACancelAtAStageStartEndsThePlanInThatStage covers), and the least time a stage
// must take in the measuring run to be interrupted from another thread reliably.
const char* const kInterruptibleStages[] = {"visibility", "mhp", "search", "refine"};
constexpr double kInterruptibleSeconds = 0.010;

TEST(PlanCancel, TheCasesReachEveryStageOfThePlan) {
  std::vector<std::string> seen;
  for (const Case& c : kCases) {
    for (const auto& [stage, seconds] : StagesOf(PartMesh(c.part, c.resolution), OptionsFor(c))) seen.push_back(stage);
  }
  for (const char* stage : {"sample", "scene", "visibility", "mhp", "search", "more_setups", "refine", "assign",
                            "cover_leftover", "report"}) {
    EXPECT_NE(std::find(seen.begin(), seen.end(), stage), seen.end()) << stage << " is never cancelled";
  }
}

TEST(PlanCancel, ACancelAtAStageStartEndsThePlanInThatStage) {
  for (const Case& c : kCases) {
    const LoadedMesh mesh = PartMesh(c.part, c.resolution);
    const PlanOptions options = OptionsFor(c);
    const auto stages = StagesOf(mesh, options);
    ASSERT_GE(stages.size(), 7u);
    for (const auto& [stage, seconds] : stages) {
      StopToken token;
      StageProbe probe(token, stage, /*at_begin=*/true);
      auto plan = PlanSetups(mesh, options, token, &probe);
      const double latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - probe.cancel_time()).count();
      ASSERT_FALSE(plan.ok()) << stage;
      EXPECT_EQ(plan.status().code(), absl::StatusCode::kCancelled) << stage << ": " << plan.status();
      // No later stage began: the stage itself saw the cancel.
      EXPECT_EQ(probe.stages().back(), stage) << "the plan went on past " << stage;
      std::printf("%s, setups %d (0: auto), cancel at the start of %-14s (runs %7.1f ms): returned after %6.2f ms\n",
                  c.part, c.setups, stage.c_str(), 1e3 * seconds, latency_ms);
    }
  }
}

// One plan of `mesh` with a watcher thread that requests the stop `delay_s` after `stage` began.
struct HalfwayRun {
  absl::Status status;
  std::string cancelled_in;  // the stage running when the stop was requested; "" if none was
  std::string last_stage;    // the last stage the plan began
  double latency_ms = 0;     // from the request to PlanSetups returning
};
HalfwayRun CancelDuring(const LoadedMesh& mesh, const PlanOptions& options, const std::string& stage, double delay_s) {
  StopToken token;
  StageProbe probe(token, stage, /*at_begin=*/false);
  bool done = false;
  std::thread watcher([&] {
    if (!probe.WaitForStage(done)) return;
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    probe.CancelNow(done);
  });
  auto plan = PlanSetups(mesh, options, token, &probe);
  const Clock::time_point end = Clock::now();
  {
    std::lock_guard<std::mutex> lock(probe.mutex());
    done = true;
  }
  probe.started().notify_all();
  watcher.join();
  HalfwayRun run;
  run.status = plan.status();
  run.cancelled_in = probe.cancelled_in();
  run.last_stage = probe.stages().back();
  run.latency_ms = std::chrono::duration<double, std::milli>(end - probe.cancel_time()).count();
  return run;
}

// A cancel from another thread while a stage runs ends the plan in that stage. When the watcher's
// request comes too late (the stage finished first), the run is repeated with a shorter delay,
// down to none; the test fails unless, for every interruptible stage that runs long enough, one
// cancel landed inside it and the plan ended there with CANCELLED. Any cancel requested while the plan ran must end it,
// except in the last stage after its last poll.
// Which stages run long enough depends on the machine (the pocket box's stages are near the limit),
// so the count is over both cases: the torus's visibility and mhp stages run several times it.
TEST(PlanCancel, ACancelHalfwayThroughAStageEndsThePlanInThatStage) {
  int tested = 0;
  for (const Case& c : {kCases[1], kCases[2]}) {
    const LoadedMesh mesh = PartMesh(c.part, c.resolution);
    const PlanOptions options = OptionsFor(c);
    for (const auto& [stage, seconds] : StagesOf(mesh, options)) {
      if (std::find(std::begin(kInterruptibleStages), std::end(kInterruptibleStages), stage) ==
              std::end(kInterruptibleStages) ||
          seconds < kInterruptibleSeconds) {
        continue;
      }
      ++tested;
      bool landed = false;
      for (const double share : {0.5, 0.25, 0.1, 0.0, 0.0, 0.0}) {
        const HalfwayRun run = CancelDuring(mesh, options, stage, share * seconds);
        if (run.cancelled_in.empty()) continue;  // the plan finished before the request
        if (run.cancelled_in != "report") {
          EXPECT_EQ(run.status.code(), absl::StatusCode::kCancelled)
              << "a cancel during " << run.cancelled_in << " was ignored: " << run.status;
        }
        if (run.cancelled_in == stage && run.last_stage == stage && absl::IsCancelled(run.status)) {
          std::printf("%s, setups %d (0: auto), cancel %3.0f%% into %-14s (runs %7.1f ms): returned after %6.2f ms\n",
                      c.part, c.setups, 100 * share, stage.c_str(), 1e3 * seconds, run.latency_ms);
          landed = true;
          break;
        }
      }
      EXPECT_TRUE(landed) << c.part << ", setups " << c.setups << ": no cancel landed inside " << stage << " ("
                          << 1e3 * seconds << " ms)";
    }
  }
  EXPECT_GE(tested, 2) << "too few stages long enough to interrupt";
}

}  // namespace
}  // namespace sp
