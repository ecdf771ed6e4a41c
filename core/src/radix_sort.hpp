// Internal: a stable LSD radix sort on 64-bit keys, 16 bits a pass.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace quadify::detail {

// Sorts `items` by key(item) (uint64_t) ascending, keeping the given order among equal keys. Only the low
// `key_bits` bits are compared; passes where every item has the same digit are skipped.
template <typename T, typename Key>
void stable_radix_sort(std::vector<T>& items, Key key, int key_bits = 64) {
  const size_t n = items.size();
  if (n < 2) return;
  std::vector<T> buffer(n);
  std::vector<uint32_t> count(1u << 16);
  for (int shift = 0; shift < key_bits; shift += 16) {
    std::fill(count.begin(), count.end(), 0u);
    for (const T& item : items) ++count[(key(item) >> shift) & 0xFFFF];
    if (count[(key(items[0]) >> shift) & 0xFFFF] == n) continue;
    uint32_t sum = 0;
    for (uint32_t& c : count) sum += std::exchange(c, sum);
    for (const T& item : items) buffer[count[(key(item) >> shift) & 0xFFFF]++] = item;
    items.swap(buffer);
  }
}

}  // namespace quadify::detail
