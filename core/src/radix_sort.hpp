// Internal: a stable LSD radix sort on 64-bit keys, on a few threads.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

namespace quadify::detail {

// Sorts `items` by key(item) (uint64_t) ascending, keeping the given order among equal keys. Only the low
// `key_bits` bits are compared; passes where every item has the same digit are skipped. Digits are 16 bits, or 8
// below 2^16 items, where clearing and summing 2^16 counters a pass would cost more than the items (any digit width
// gives the same order: the stable one). With `threads` > 1 (0: all cores) and enough items, each pass counts and
// scatters contiguous slices on their own threads, each slice's items of a digit placed after the earlier slices'
// ones: the result is the stable order, the same whatever the thread count.
template <typename T, typename Key>
void stable_radix_sort(std::vector<T>& items, Key key, int key_bits = 64, int threads = 1) {
  const size_t n = items.size();
  if (n < 2) return;
  constexpr size_t kMinSlice = size_t{1} << 16;  // below, a thread start costs more than its slice
  const size_t cores = threads > 0 ? static_cast<size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  const size_t slices = std::clamp<size_t>(n / kMinSlice, 1, cores);
  const int digit_bits = n < (size_t{1} << 16) ? 8 : 16;
  const size_t digits = size_t{1} << digit_bits;
  const uint64_t digit_mask = digits - 1;
  // The passes scatter from `from` into `to` and swap them; the buffer is left uninitialised (every pass writes all of
  // it; a vector would clear it first, on one thread).
  const std::unique_ptr<T[]> buffer = std::make_unique_for_overwrite<T[]>(n);
  T* from = items.data();
  T* to = buffer.get();
  std::vector<uint32_t> count(slices * digits);  // [slice · digits + digit]
  auto slice_begin = [&](size_t s) { return n * s / slices; };
  auto on_slices = [&](auto&& fn) {
    if (slices == 1) return fn(0);
    std::vector<std::thread> pool;
    pool.reserve(slices - 1);
    for (size_t s = 1; s < slices; ++s) pool.emplace_back(fn, s);
    fn(0);
    for (auto& t : pool) t.join();
  };
  for (int shift = 0; shift < key_bits; shift += digit_bits) {
    on_slices([&](size_t s) {
      uint32_t* c = count.data() + s * digits;
      std::fill(c, c + digits, 0u);
      for (size_t i = slice_begin(s), end = slice_begin(s + 1); i < end; ++i) ++c[(key(from[i]) >> shift) & digit_mask];
    });
    const uint64_t first = (key(from[0]) >> shift) & digit_mask;
    uint32_t same = 0;
    for (size_t s = 0; s < slices; ++s) same += count[s * digits + first];
    if (same == n) continue;
    uint32_t sum = 0;  // where each slice's items of each digit start: digit by digit, slice by slice
    for (size_t d = 0; d < digits; ++d) {
      for (size_t s = 0; s < slices; ++s) sum += std::exchange(count[s * digits + d], sum);
    }
    on_slices([&](size_t s) {
      uint32_t* c = count.data() + s * digits;
      for (size_t i = slice_begin(s), end = slice_begin(s + 1); i < end; ++i) {
        to[c[(key(from[i]) >> shift) & digit_mask]++] = from[i];
      }
    });
    std::swap(from, to);
  }
  if (from != items.data()) {  // an odd number of passes: the sorted items are in the buffer
    on_slices(
        [&](size_t s) { std::copy(from + slice_begin(s), from + slice_begin(s + 1), items.data() + slice_begin(s)); });
  }
}

}  // namespace quadify::detail
