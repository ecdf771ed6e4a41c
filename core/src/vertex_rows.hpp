// Internal: per-vertex lists in compressed rows (smoothing's neighbours and faces, remesh's corners on quads).
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

namespace quadify::detail {

// Compressed rows: items of row v are items[start[v] .. start[v + 1]).
struct VertexRows {
  std::vector<uint32_t> start, items;
  std::span<const uint32_t> row(size_t v) const {
    return std::span<const uint32_t>(items.data() + start[v], items.data() + start[v + 1]);
  }
};

// The rows of `vertices` vertices from `for_each_pair(emit)`, which calls emit(vertex, item) for every pair, the same
// pairs in the same order each time it is called (twice: once to count, once to fill). A row's items keep that order.
template <typename ForEachPair>
VertexRows vertex_rows(size_t vertices, ForEachPair for_each_pair) {
  VertexRows rows;
  rows.start.assign(vertices + 1, 0);
  for_each_pair([&](size_t v, uint32_t) { ++rows.start[v + 1]; });
  std::partial_sum(rows.start.begin(), rows.start.end(), rows.start.begin());
  rows.items.resize(rows.start.back());
  std::vector<uint32_t> fill(rows.start.begin(), rows.start.end() - 1);
  for_each_pair([&](size_t v, uint32_t item) { rows.items[fill[v]++] = item; });
  return rows;
}

}  // namespace quadify::detail
