// The one parallel loop of the project: oneTBB over [0, n) in chunks, polling the StopToken between
// chunks so cancellation and deadlines stop long stages promptly. Each index is processed by
// exactly one chunk, so results written per index do not depend on scheduling. Also the parallel
// selection built on it (ParallelSelect), whose result is the serial one.
#ifndef SETUP_PLANNER_CORE_COMMON_PARALLEL_FOR_H_
#define SETUP_PLANNER_CORE_COMMON_PARALLEL_FOR_H_

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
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

// The indices i in [0, n) with keep(i), in increasing order: each range of `grain` indices is
// counted, then copied to its place, both in parallel. Errors: the token's status once it fires.
template <typename Keep>
absl::StatusOr<std::vector<int32_t>> ParallelSelect(size_t n, size_t grain, const StopToken& stop, Keep&& keep) {
  grain = grain > 0 ? grain : 1;
  const size_t ranges = (n + grain - 1) / grain;
  std::vector<size_t> first(ranges + 1, 0);  // first[r + 1]: the count of range r, then the prefix sum
  auto range_end = [&](size_t r) { return std::min(n, (r + 1) * grain); };
  absl::Status counted = ParallelForChunks(ranges, 1, stop, [&](size_t begin, size_t end) {
    for (size_t r = begin; r < end; ++r) {
      for (size_t i = r * grain; i < range_end(r); ++i) first[r + 1] += keep(i) ? 1 : 0;
    }
  });
  if (!counted.ok()) return counted;
  for (size_t r = 0; r < ranges; ++r) first[r + 1] += first[r];
  std::vector<int32_t> out(first.back());
  absl::Status copied = ParallelForChunks(ranges, 1, stop, [&](size_t begin, size_t end) {
    for (size_t r = begin; r < end; ++r) {
      size_t at = first[r];
      for (size_t i = r * grain; i < range_end(r); ++i) {
        if (keep(i)) out[at++] = static_cast<int32_t>(i);
      }
    }
  });
  if (!copied.ok()) return copied;
  return out;
}

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_COMMON_PARALLEL_FOR_H_
