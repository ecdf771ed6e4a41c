#include "max_cardinality.hpp"

#include <lemon/matching.h>
#include <lemon/smart_graph.h>

namespace quadify::testing {

size_t maximum_matching_size(size_t node_count, const std::vector<std::pair<uint32_t, uint32_t>>& edges) {
  lemon::SmartGraph graph;
  graph.reserveNode(static_cast<int>(node_count));
  for (size_t i = 0; i < node_count; ++i) graph.addNode();
  for (const auto& [a, b] : edges)
    graph.addEdge(graph.nodeFromId(static_cast<int>(a)), graph.nodeFromId(static_cast<int>(b)));
  lemon::MaxMatching<lemon::SmartGraph> matching(graph);
  matching.run();
  return static_cast<size_t>(matching.matchingSize());
}

}  // namespace quadify::testing
