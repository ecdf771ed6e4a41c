// A fixed set of threads that run conversions, so gRPC's callback threads never block on the core. The threads may
// run at a lower scheduling priority than the rest of the process (a higher nice value), so that gRPC's own
// threads (health checks, refusals, reading requests) are not starved while conversions keep every core busy.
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
  size_t size() const { return threads_.size(); }

 private:
  void run();
  void lower_priority() const;  // of the calling thread, by nice_

  const int nice_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace quadify::server
