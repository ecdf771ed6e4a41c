#include "worker_pool.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace quadify::server {

WorkerPool::WorkerPool(size_t threads, int nice) : nice_(std::clamp(nice, 0, 19)) {
  threads = std::max<size_t>(threads, 1);
  threads_.reserve(threads);
  for (size_t i = 0; i < threads; ++i) threads_.emplace_back([this] { run(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  ready_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void WorkerPool::submit(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  ready_.notify_one();
}

void WorkerPool::run_here_or_submit(std::function<void()> job) {
  {
    std::unique_lock lock(mutex_);
    if (running_ >= threads_.size() || !jobs_.empty()) {
      jobs_.push_back(std::move(job));
      lock.unlock();
      ready_.notify_one();
      return;
    }
    ++running_;
  }
  job();  // jobs catch their own exceptions
  bool waiting;
  {
    std::lock_guard lock(mutex_);
    --running_;
    waiting = !jobs_.empty();
  }
  if (waiting) ready_.notify_one();  // queued while this one held the last place
}

void WorkerPool::lower_priority() const {
  if (nice_ == 0) return;
  // On Linux the nice value belongs to the thread, not the process: this thread's, named by its id.
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int current = getpriority(PRIO_PROCESS, tid);
  if (errno == 0 && setpriority(PRIO_PROCESS, tid, std::min(current + nice_, 19)) == 0) return;
  spdlog::warn("cannot lower a worker thread's priority by {}: {}", nice_, std::strerror(errno));
}

void WorkerPool::run() {
  lower_priority();
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [this] { return jobs_.empty() ? stopping_ : running_ < threads_.size(); });
      if (jobs_.empty()) return;  // stopping, and nothing left to run
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++running_;
    }
    job();  // jobs catch their own exceptions
    std::lock_guard lock(mutex_);
    --running_;
  }
}

}  // namespace quadify::server
