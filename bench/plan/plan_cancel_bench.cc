// Cancel latency of a real plan, stage by stage (docs/PERFORMANCE.md, "Cancellation"): plans the
// part once to learn its stages and their durations, then for each stage plans again and cancels
// halfway through it, and prints the time from the cancel to PlanSetups() returning, the
// worker-free latency of the server (whose worker returns as soon as PlanSetups does).
//   plan_cancel_bench PART [--tool-radius R] [--weld-tolerance T] [--repeat N] [--setups K|auto]
// (--setups 3 adds the more_setups stage, auto also cover_leftover when faces are left over).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/progress.h"
#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/plan/plan_setups.h"

namespace {

using Clock = std::chrono::steady_clock;

// Wakes a watcher when `stage` begins; the watcher then sleeps and cancels.
class StageWatch : public sp::Progress {
 public:
  explicit StageWatch(std::string stage) : stage_(std::move(stage)) {}
  void Report(const std::string& stage, double) override {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = stage;
    if (stage == stage_ && !begun_) {
      begun_ = true;
      cv_.notify_all();
    }
  }
  bool Wait(const bool& done) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return begun_ || done; });
    return begun_;
  }
  std::string current() {
    std::lock_guard<std::mutex> lock(mutex_);
    return current_;
  }
  std::mutex mutex_;
  std::condition_variable cv_;

 private:
  std::string stage_, current_;
  bool begun_ = false;
};

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PART [--tool-radius R] [--weld-tolerance T] [--repeat N] [--setups K|auto]\n",
                 argv[0]);
    return 2;
  }
  sp::PlanOptions options;
  options.tool.radius = 1.0;
  sp::LoadOptions load;
  int repeat = 3;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--tool-radius") options.tool.radius = std::atof(argv[i + 1]);
    if (flag == "--weld-tolerance") load.weld.relative_tolerance = std::atof(argv[i + 1]);
    if (flag == "--repeat") repeat = std::atoi(argv[i + 1]);
    if (flag == "--setups") {
      options.auto_setups = std::string(argv[i + 1]) == "auto";
      if (!options.auto_setups) options.setups = std::atoi(argv[i + 1]);
    }
  }
  auto mesh = sp::LoadMeshFile(argv[1], load);
  if (!mesh.ok()) {
    std::fprintf(stderr, "%s\n", std::string(mesh.status().message()).c_str());
    return 1;
  }
  const Clock::time_point t0 = Clock::now();
  auto full = sp::PlanSetups(*mesh, options);
  if (!full.ok()) {
    std::fprintf(stderr, "%s\n", std::string(full.status().message()).c_str());
    return 1;
  }
  std::printf("%s: %zu faces, uncancelled plan %.2f s\n", argv[1], mesh->mesh.faces.size(),
              Ms(Clock::now() - t0) / 1e3);
  std::printf("%-12s %10s %12s %12s %s\n", "stage", "stage_ms", "median_ms", "max_ms", "(cancel halfway -> return)");
  for (const auto& timing : full->stats.timings) {
    std::vector<double> latencies;
    std::string ended_in;
    for (int r = 0; r < repeat; ++r) {
      sp::StopToken token;
      StageWatch watch(timing.stage);
      bool done = false;
      Clock::time_point cancelled{};
      std::thread watcher([&] {
        if (!watch.Wait(done)) return;
        std::this_thread::sleep_for(std::chrono::duration<double>(0.5 * timing.seconds));
        std::lock_guard<std::mutex> lock(watch.mutex_);
        if (done) return;
        cancelled = Clock::now();
        token.RequestStop();
      });
      auto plan = sp::PlanSetups(*mesh, options, token, &watch);
      const Clock::time_point end = Clock::now();
      {
        std::lock_guard<std::mutex> lock(watch.mutex_);
        done = true;
      }
      watch.cv_.notify_all();
      watcher.join();
      if (plan.ok() || cancelled == Clock::time_point{}) continue;  // finished before the cancel
      latencies.push_back(Ms(end - cancelled));
      ended_in = watch.current();
    }
    std::sort(latencies.begin(), latencies.end());
    if (latencies.empty()) {
      std::printf("%-12s %10.1f %12s %12s\n", timing.stage.c_str(), 1e3 * timing.seconds, "-", "-");
      continue;
    }
    std::printf("%-12s %10.1f %12.1f %12.1f  (%zu runs, ended in %s)\n", timing.stage.c_str(), 1e3 * timing.seconds,
                latencies[latencies.size() / 2], latencies.back(), latencies.size(), ended_in.c_str());
  }
  return 0;
}
