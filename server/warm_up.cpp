#include "warm_up.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace quadify::server {

bool prefault_heap(size_t bytes, unsigned threads) {
  if (bytes == 0) return true;
  // volatile: the writes are the point, and a compiler may drop a malloc, stores and free that nothing reads
  volatile char* const block = static_cast<char*>(std::malloc(bytes));
  if (block == nullptr) return false;
  const size_t page = static_cast<size_t>(std::max(sysconf(_SC_PAGESIZE), 1L));
  const size_t pages = (bytes + page - 1) / page;
  threads = std::clamp<unsigned>(threads, 1, 64);
  auto touch = [&](size_t slice) {
    const size_t first = pages * slice / threads, last = pages * (slice + 1) / threads;
    for (size_t p = first; p < last; ++p) block[std::min(p * page, bytes - 1)] = 0;
  };
  std::vector<std::thread> helpers;
  for (unsigned slice = 1; slice < threads; ++slice) helpers.emplace_back(touch, slice);
  touch(0);
  for (std::thread& helper : helpers) helper.join();
  std::free(const_cast<char*>(block));
  return true;
}

size_t resident_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtoull(line.c_str() + 6, nullptr, 10) << 10;  // "VmRSS: N kB"
  }
  return 0;
}

}  // namespace quadify::server
