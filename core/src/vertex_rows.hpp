// Internal: per-vertex lists in compressed rows (smoothing's neighbours and faces, the corners of elements at a
// vertex), and vertices in classes no two of whose vertices share an element (smoothing's and remesh's moves side by
// side).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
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

// Row v: N·f + k for every corner k of element f (of `elements`, each an array of N vertex indices) that is vertex v.
template <typename Elements>
VertexRows corner_rows(size_t vertices, const Elements& elements) {
  return vertex_rows(vertices, [&](auto&& emit) {
    for (size_t f = 0; f < elements.size(); ++f) {
      const size_t n = std::size(elements[f]);
      for (size_t k = 0; k < n; ++k) emit(elements[f][k], static_cast<uint32_t>(n * f + k));
    }
  });
}

// `order`'s vertices (of `vertices`) in classes, no two vertices of one class sharing an element, each class in
// `order`'s order: a move that reads its vertex's elements and writes only that vertex then runs side by side with the
// others of its class, the same result on any number of threads. Greedy, in `order`: each vertex takes the first class
// that none of the vertices before it sharing an element with it has. for_each_sharing(v, visit) calls visit(u) for
// every corner u of every element at v (v itself and repeats allowed).
template <typename ForEachSharing>
std::vector<std::vector<uint32_t>> independent_classes(size_t vertices, std::span<const uint32_t> order,
                                                       ForEachSharing for_each_sharing) {
  constexpr uint32_t kNoClass = ~uint32_t{0};
  std::vector<uint32_t> class_of(vertices, kNoClass);
  std::vector<size_t> seen_by;  // per class: the last vertex that found it taken among the vertices sharing with it
  std::vector<std::vector<uint32_t>> classes;
  for (uint32_t v : order) {
    for_each_sharing(v, [&](uint32_t u) {
      if (class_of[u] != kNoClass) seen_by[class_of[u]] = v;
    });
    uint32_t k = 0;
    while (k < classes.size() && seen_by[k] == v) ++k;
    if (k == classes.size()) {
      classes.emplace_back();
      seen_by.push_back(vertices);
    }
    class_of[v] = k;
    classes[k].push_back(v);
  }
  return classes;
}

}  // namespace quadify::detail
