// The server's worker pool: every submitted task runs, from any number of submitting threads, and
// its writes are visible after the pool is destroyed (run under ThreadSanitizer by scripts/tsan.sh,
// which reports a missing happens-before edge between Submit, the task and the destructor).
#include "server/worker_pool.h"

#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace sp::server {
namespace {

TEST(WorkerPool, EveryTaskFromEverySubmitterRunsOnceBeforeTheDestructorReturns) {
  constexpr int kSubmitters = 4, kTasksEach = 500;
  // Plain ints, one per task: only the pool's own synchronisation orders the writes and reads.
  std::vector<int> runs(kSubmitters * kTasksEach, 0);
  {
    WorkerPool pool(3);
    std::vector<std::thread> submitters;
    for (int s = 0; s < kSubmitters; ++s) {
      submitters.emplace_back([&, s] {
        for (int i = 0; i < kTasksEach; ++i) pool.Submit([&runs, k = s * kTasksEach + i] { ++runs[k]; });
      });
    }
    for (std::thread& t : submitters) t.join();
  }  // drains the queue, then joins the workers
  for (size_t k = 0; k < runs.size(); ++k) ASSERT_EQ(runs[k], 1) << "task " << k;
}

TEST(WorkerPool, OneThreadRunsTasksInSubmissionOrder) {
  std::vector<int> order;
  {
    WorkerPool pool(1);
    for (int i = 0; i < 100; ++i) pool.Submit([&order, i] { order.push_back(i); });
  }
  std::vector<int> expected(100);
  for (int i = 0; i < 100; ++i) expected[i] = i;
  EXPECT_EQ(order, expected);
}

}  // namespace
}  // namespace sp::server
