// Cooperative cancellation shared by every stage: a cancel flag plus an optional deadline.
// The server sets it from gRPC cancellation and deadlines; stages poll it between and inside
// their loops and return absl::CancelledError / absl::DeadlineExceededError.
#ifndef SETUP_PLANNER_CORE_COMMON_STOP_TOKEN_H_
#define SETUP_PLANNER_CORE_COMMON_STOP_TOKEN_H_

#include <atomic>
#include <chrono>
#include <memory>

#include "absl/status/status.h"

namespace sp {

class StopToken {
 public:
  using Clock = std::chrono::steady_clock;

  StopToken() : state_(std::make_shared<State>()) {}

  // Copies share the same state, so a copy handed to a worker sees the cancel.
  void RequestStop() const { state_->cancelled.store(true, std::memory_order_relaxed); }
  void SetDeadline(Clock::time_point deadline) const {
    state_->deadline_ns.store(deadline.time_since_epoch().count(), std::memory_order_relaxed);
  }

  bool StopRequested() const { return !Check().ok(); }

  // OK, or Cancelled / DeadlineExceeded.
  absl::Status Check() const {
    if (state_->cancelled.load(std::memory_order_relaxed)) {
      return absl::CancelledError("the request was cancelled");
    }
    const auto deadline = state_->deadline_ns.load(std::memory_order_relaxed);
    if (deadline != kNoDeadline && Clock::now().time_since_epoch().count() >= deadline) {
      return absl::DeadlineExceededError("the deadline expired before the plan finished");
    }
    return absl::OkStatus();
  }

 private:
  static constexpr Clock::rep kNoDeadline = Clock::rep{-1};
  struct State {
    std::atomic<bool> cancelled{false};
    std::atomic<Clock::rep> deadline_ns{kNoDeadline};
  };
  std::shared_ptr<State> state_;
};

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_COMMON_STOP_TOKEN_H_
