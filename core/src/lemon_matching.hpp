// LEMON's weighted blossom behind a plain interface, in a translation unit of its own: LEMON 1.3.1 (Debian 12)
// calls std::allocator::construct/destroy, which C++20 removed, so lemon_matching.cpp is built as C++17.
#pragma once

#include <cstdint>
#include <vector>

namespace quadify::detail {

// A maximum-weight matching of the graph on nodes 0 … node_count − 1 with edges (ends[2i], ends[2i + 1]) of
// weight weights[i]; returns each node's mate, or −1 (all −1 if the solver could not run: out of memory, or no
// thread for its large stack).
std::vector<int32_t> max_weight_matching(int32_t node_count, const std::vector<int32_t>& ends,
                                         const std::vector<int64_t>& weights);

// A maximum-weight perfect matching of the same kind of graph; empty if the graph has none.
std::vector<int32_t> max_weight_perfect_matching(int32_t node_count, const std::vector<int32_t>& ends,
                                                 const std::vector<int64_t>& weights);

}  // namespace quadify::detail
