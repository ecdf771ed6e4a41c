// A fixed set of threads that run conversions, so gRPC's callback threads never block on the core for long. The
// threads may run at a lower scheduling priority than the rest of the process (a higher nice value), so that gRPC's
// own threads (health checks, refusals, reading requests) are not starved while conversions keep every core busy.
// A small job may instead run on the thread that brings it, when a worker is idle (run_here_or_submit): never more
// than size() jobs run at once, wherever they run.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace quadify::server {

class WorkerPool {
 public:
  // `nice`: how much lower the pool's threads (and the threads a job starts, which inherit it) run, 0–19.
  explicit WorkerPool(size_t threads, int nice = 0);
  ~WorkerPool();  // runs every job already submitted, then joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void submit(std::function<void()> job);
  // Runs `job` on the calling thread, at its priority, when fewer than size() jobs run and none waits (a worker would
  // be idle: handing the job over and back costs thread wake-ups: docs/PERFORMANCE.md, "Small requests");
  // else queues it as submit does. For jobs short enough to hold the caller (gRPC's callback thread) that long.
  void run_here_or_submit(std::function<void()> job);
  size_t size() const { return threads_.size(); }

 private:
  void run();
  void lower_priority() const;  // of the calling thread, by nice_

  const int nice_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> jobs_;
  size_t running_ = 0;  // jobs running, on the pool's threads or their callers'
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace quadify::server
