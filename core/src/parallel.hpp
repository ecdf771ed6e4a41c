// Internal: running fixed-size blocks of a loop on a few threads. Blocks are the same whatever the thread
// count, so per-block results combined in block order are identical on every machine.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

#include "quadify/control.hpp"

namespace quadify::detail {

constexpr size_t kBlock = 1u << 15;

inline size_t block_count(size_t n, size_t block = kBlock) { return (n + block - 1) / block; }

// Calls fn(block, begin, end) for every block of [0, n) on up to `threads` threads (0: all cores).
// The first exception thrown by fn is rethrown here after all threads have stopped.
template <typename Fn>
void for_each_block(size_t n, int threads, Fn&& fn, size_t block_size = kBlock) {
  const size_t blocks = block_count(n, block_size);
  // One block runs on the caller without asking how many cores there are: glibc reads that from /sys (three system
  // calls), which a small mesh's few dozen loops would pay on every conversion.
  size_t workers = blocks <= 1   ? 1
                   : threads > 0 ? static_cast<size_t>(threads)
                                 : std::max(1u, std::thread::hardware_concurrency());
  workers = std::min(workers, blocks);
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (size_t b; !failed.load(std::memory_order_relaxed) && (b = next.fetch_add(1)) < blocks;) {
      try {
        fn(b, b * block_size, std::min(n, (b + 1) * block_size));
      } catch (...) {
        if (!failed.exchange(true)) error = std::current_exception();
      }
    }
  };
  if (workers <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

// RunControl::keep_going for the body of for_each_block: cancellation is polled on every thread, progress is
// reported only on the thread that called for_each_block, as RunControl promises its caller.
class BlockControl {
 public:
  explicit BlockControl(const RunControl& control) : control_(control), caller_(std::this_thread::get_id()) {}
  bool keep_going(Stage stage, size_t done, size_t total) const {
    if (std::this_thread::get_id() == caller_) return control_.keep_going(stage, done, total);
    return !(control_.cancelled && control_.cancelled());
  }

 private:
  const RunControl& control_;
  std::thread::id caller_;
};

}  // namespace quadify::detail
