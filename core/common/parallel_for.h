// The one parallel loop of the project: oneTBB over [0, n) in chunks, polling the StopToken between
// chunks so cancellation and deadlines stop long stages promptly. Each index is processed by
// exactly one chunk, so results written per index do not depend on scheduling.
#ifndef SETUP_PLANNER_CORE_COMMON_PARALLEL_FOR_H_
#define SETUP_PLANNER_CORE_COMMON_PARALLEL_FOR_H_

#include <atomic>
#include <cstddef>

#include "absl/status/status.h"
#include "core/common/stop_token.h"
#include "tbb/blocked_range.h"
#include "tbb/parallel_for.h"

namespace sp {

// Calls chunk(begin, end) for consecutive ranges covering [0, n), `grain` indices at a time
// (at least 1), in parallel. Returns OK, or the token's Cancelled / DeadlineExceeded status once it
// fires (later chunks are skipped; outputs are then partial).
template <typename Chunk>
absl::Status ParallelForChunks(size_t n, size_t grain, const StopToken& stop, Chunk&& chunk) {
  std::atomic<bool> stopped{false};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, grain > 0 ? grain : 1),
                    [&](const tbb::blocked_range<size_t>& range) {
                      if (stopped.load(std::memory_order_relaxed)) return;
                      if (stop.StopRequested()) {
                        stopped.store(true, std::memory_order_relaxed);
                        return;
                      }
                      chunk(range.begin(), range.end());
                    });
  return stopped.load() ? stop.Check() : absl::OkStatus();
}

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_COMMON_PARALLEL_FOR_H_
