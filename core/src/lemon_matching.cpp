#include "lemon_matching.hpp"

#include <lemon/matching.h>
#include <lemon/smart_graph.h>

namespace quadify::detail {

std::vector<int32_t> max_weight_matching(int32_t node_count, const std::vector<int32_t>& ends,
                                         const std::vector<int64_t>& weights) {
  using Graph = lemon::SmartGraph;
  Graph graph;
  graph.reserveNode(node_count);
  graph.reserveEdge(static_cast<int>(weights.size()));
  for (int32_t i = 0; i < node_count; ++i) graph.addNode();
  Graph::EdgeMap<int64_t> weight(graph);
  for (size_t i = 0; i < weights.size(); ++i) {
    const Graph::Edge e = graph.addEdge(graph.nodeFromId(ends[2 * i]), graph.nodeFromId(ends[2 * i + 1]));
    weight[e] = weights[i];
  }
  lemon::MaxWeightedMatching<Graph, Graph::EdgeMap<int64_t>> solver(graph, weight);
  solver.run();  // fractionalInit() (a warm start from the fractional matching), then start()
  std::vector<int32_t> mate(static_cast<size_t>(node_count), -1);
  for (int32_t i = 0; i < node_count; ++i) {
    const Graph::Node m = solver.mate(graph.nodeFromId(i));
    if (m != lemon::INVALID) mate[static_cast<size_t>(i)] = graph.id(m);
  }
  return mate;
}

}  // namespace quadify::detail
