// Internal: a stable LSD radix sort on 64-bit keys.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace quadify::detail {

// Sorts `items` by key(item) (uint64_t) ascending, keeping the given order among equal keys. Only the low
// `key_bits` bits are compared; passes where every item has the same digit are skipped. Digits are 16 bits, or 8
// below 2^16 items, where clearing and summing 2^16 counters a pass would cost more than the items (any digit width
// gives the same order: the stable one).
template <typename T, typename Key>
void stable_radix_sort(std::vector<T>& items, Key key, int key_bits = 64) {
  const size_t n = items.size();
  if (n < 2) return;
  const int digit_bits = n < (size_t{1} << 16) ? 8 : 16;
  const uint64_t digit_mask = (uint64_t{1} << digit_bits) - 1;
  std::vector<T> buffer(n);
  std::vector<uint32_t> count(size_t{1} << digit_bits);
  for (int shift = 0; shift < key_bits; shift += digit_bits) {
    std::fill(count.begin(), count.end(), 0u);
    for (const T& item : items) ++count[(key(item) >> shift) & digit_mask];
    if (count[(key(items[0]) >> shift) & digit_mask] == n) continue;
    uint32_t sum = 0;
    for (uint32_t& c : count) sum += std::exchange(c, sum);
    for (const T& item : items) buffer[count[(key(item) >> shift) & digit_mask]++] = item;
    items.swap(buffer);
  }
}

}  // namespace quadify::detail
