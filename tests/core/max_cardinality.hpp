// An independent reference for repair's cardinality: LEMON's unweighted maximum matching (Edmonds' blossom
// algorithm), built apart as C++17 (see core/CMakeLists.txt), so this header includes no quadify header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace quadify::testing {

// The size of a maximum-cardinality matching of the graph on `node_count` nodes with these edges.
size_t maximum_matching_size(size_t node_count, const std::vector<std::pair<uint32_t, uint32_t>>& edges);

}  // namespace quadify::testing
