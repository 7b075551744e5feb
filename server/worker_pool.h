// A fixed pool of threads for the heavy part of every RPC (mesh decoding, planning, MHP), so that
// gRPC's own threads only accept, admit and finish calls (the callback API must never block them).
// Tasks run in submission order; the pool is sized to the cores by the server.
#ifndef SETUP_PLANNER_SERVER_WORKER_POOL_H_
#define SETUP_PLANNER_SERVER_WORKER_POOL_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sp::server {

class WorkerPool {
 public:
  // `threads` >= 1.
  explicit WorkerPool(int threads);
  // Runs every task already submitted, then joins the threads.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Queues `task`. Tasks must not throw (the service catches everything inside its tasks).
  void Submit(std::function<void()> task);

  int size() const { return static_cast<int>(threads_.size()); }

  // Number of hardware threads, at least 1.
  static int DefaultSize();

 private:
  void Run();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_WORKER_POOL_H_
