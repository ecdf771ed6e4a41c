// The worker pool alone, without gRPC: every job runs once, on one of the pool's threads, and the destructor runs
// what was submitted before it joins. Under ThreadSanitizer (scripts/test --sanitize=thread) this is the hand-off
// the server makes: jobs submitted from several threads, each writing state that is read once the pool is gone.
#include "worker_pool.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace quadify::server {
namespace {

TEST(WorkerPool, EveryJobSubmittedFromSeveralThreadsRunsOnceOnAPoolThread) {
  constexpr int kSubmitters = 4, kJobsEach = 250;
  std::vector<int> runs(kSubmitters * kJobsEach, 0);  // each slot written by its own job only
  std::mutex ids_mutex;
  std::set<std::thread::id> ids;
  {
    WorkerPool pool(3);
    std::vector<std::thread> submitters;
    for (int s = 0; s < kSubmitters; ++s) {
      submitters.emplace_back([&, s] {
        for (int j = 0; j < kJobsEach; ++j) {
          pool.submit([&, slot = s * kJobsEach + j] {
            ++runs[slot];
            std::lock_guard lock(ids_mutex);
            ids.insert(std::this_thread::get_id());
          });
        }
      });
    }
    for (std::thread& t : submitters) t.join();
  }  // the destructor runs what is left, then joins: `runs` is complete here
  for (size_t slot = 0; slot < runs.size(); ++slot) EXPECT_EQ(runs[slot], 1) << "job " << slot;
  EXPECT_GE(ids.size(), 1u);
  EXPECT_LE(ids.size(), 3u);
  EXPECT_EQ(ids.count(std::this_thread::get_id()), 0u);  // never on the submitting threads
}

TEST(WorkerPool, ZeroThreadsMeansOne) {
  WorkerPool pool(0);
  EXPECT_EQ(pool.size(), 1u);
  std::atomic<int> ran{0};
  pool.submit([&] { ++ran; });
  while (ran.load() == 0) std::this_thread::yield();
  EXPECT_EQ(ran.load(), 1);
}

int nice_of_this_thread() { return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid))); }

// The pool's threads run `nice` lower than the thread that made the pool, and so do the threads a job starts (the
// core's parallel stages); the rest of the process keeps its priority.
TEST(WorkerPool, ThreadsRunAtTheLowerPriorityAndPassItOnTheCallerKeepsItsOwn) {
  const int caller = nice_of_this_thread();
  ASSERT_LE(caller, 12) << "the test needs room for +7";
  int in_job = -100, in_child = -100;
  {
    WorkerPool pool(1, 7);
    pool.submit([&] {
      in_job = nice_of_this_thread();
      std::thread child([&] { in_child = nice_of_this_thread(); });
      child.join();
    });
  }
  EXPECT_EQ(in_job, caller + 7);
  EXPECT_EQ(in_child, caller + 7);
  EXPECT_EQ(nice_of_this_thread(), caller);
}

}  // namespace
}  // namespace quadify::server
