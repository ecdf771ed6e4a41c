// The worker pool alone, without gRPC: every job runs once, on one of the pool's threads, and the destructor runs
// what was submitted before it joins. Under ThreadSanitizer (scripts/test --sanitize=thread) this is the hand-off
// the server makes: jobs submitted from several threads, each writing state that is read once the pool is gone.
#include "worker_pool.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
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

// run_here_or_submit: on the caller's thread while a worker is idle; queued for a worker while every place is taken
// (here, by a job the caller holds running on another thread); and from several threads at once never more than
// size() jobs at a time, each run once.
TEST(WorkerPool, RunsHereWhenAWorkerIsIdleAndQueuesWhenNone) {
  WorkerPool pool(1);
  std::thread::id ran_on;
  pool.run_here_or_submit([&] { ran_on = std::this_thread::get_id(); });
  EXPECT_EQ(ran_on, std::this_thread::get_id());  // returned after the job ran: the write is visible

  std::mutex mutex;
  std::condition_variable changed;
  bool holding = false, release = false;
  std::atomic<bool> queued_ran{false};
  std::atomic<std::thread::id> queued_on{};
  std::thread holder([&] {
    pool.run_here_or_submit([&] {
      std::unique_lock lock(mutex);
      holding = true;
      changed.notify_all();
      changed.wait(lock, [&] { return release; });
    });
  });
  {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return holding; });
  }
  pool.run_here_or_submit([&] {
    queued_on = std::this_thread::get_id();
    queued_ran = true;
  });
  EXPECT_FALSE(queued_ran.load()) << "the only place is held: the job must wait for it, not run here";
  {
    std::lock_guard lock(mutex);
    release = true;
  }
  changed.notify_all();
  holder.join();
  while (!queued_ran.load()) std::this_thread::yield();
  EXPECT_NE(queued_on.load(), std::this_thread::get_id());
}

TEST(WorkerPool, NeverMoreThanItsSizeAtOnceWhereverTheJobsRun) {
  constexpr int kCallers = 6, kJobsEach = 200;
  std::atomic<int> running{0}, most{0}, inline_runs{0};
  std::vector<int> runs(kCallers * kJobsEach, 0);
  {
    WorkerPool pool(2);
    std::vector<std::thread> callers;
    for (int c = 0; c < kCallers; ++c) {
      callers.emplace_back([&, c] {
        const auto caller = std::this_thread::get_id();
        for (int j = 0; j < kJobsEach; ++j) {
          pool.run_here_or_submit([&, caller, slot = c * kJobsEach + j] {
            const int now = ++running;
            for (int seen = most.load(); now > seen && !most.compare_exchange_weak(seen, now);) {
            }
            if (std::this_thread::get_id() == caller) ++inline_runs;
            ++runs[slot];
            std::this_thread::sleep_for(std::chrono::microseconds(20));
            --running;
          });
        }
      });
    }
    for (std::thread& t : callers) t.join();
  }
  for (size_t slot = 0; slot < runs.size(); ++slot) EXPECT_EQ(runs[slot], 1) << "job " << slot;
  EXPECT_LE(most.load(), 2);
  EXPECT_GT(inline_runs.load(), 0);
  EXPECT_LT(inline_runs.load(), kCallers * kJobsEach) << "with six callers and two places, some must queue";
}

}  // namespace
}  // namespace quadify::server
