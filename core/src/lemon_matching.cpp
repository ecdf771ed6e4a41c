#include "lemon_matching.hpp"

#include <lemon/matching.h>
#include <lemon/smart_graph.h>

namespace quadify::detail {

namespace {

using Graph = lemon::SmartGraph;

void build(Graph& graph, Graph::EdgeMap<int64_t>& weight, int32_t node_count, const std::vector<int32_t>& ends,
           const std::vector<int64_t>& weights) {
  graph.reserveNode(node_count);
  graph.reserveEdge(static_cast<int>(weights.size()));
  for (int32_t i = 0; i < node_count; ++i) graph.addNode();
  for (size_t i = 0; i < weights.size(); ++i) {
    const Graph::Edge e = graph.addEdge(graph.nodeFromId(ends[2 * i]), graph.nodeFromId(ends[2 * i + 1]));
    weight.set(e, weights[i]);
  }
}

template <typename Solver>
std::vector<int32_t> mates(const Graph& graph, const Solver& solver, int32_t node_count) {
  std::vector<int32_t> mate(static_cast<size_t>(node_count), -1);
  for (int32_t i = 0; i < node_count; ++i) {
    const Graph::Node m = solver.mate(graph.nodeFromId(i));
    if (m != lemon::INVALID) mate[static_cast<size_t>(i)] = graph.id(m);
  }
  return mate;
}

}  // namespace

std::vector<int32_t> max_weight_matching(int32_t node_count, const std::vector<int32_t>& ends,
                                         const std::vector<int64_t>& weights) {
  Graph graph;
  Graph::EdgeMap<int64_t> weight(graph);
  build(graph, weight, node_count, ends, weights);
  lemon::MaxWeightedMatching<Graph, Graph::EdgeMap<int64_t>> solver(graph, weight);
  solver.run();  // fractionalInit() (a warm start from the fractional matching), then start()
  return mates(graph, solver, node_count);
}

std::vector<int32_t> max_weight_perfect_matching(int32_t node_count, const std::vector<int32_t>& ends,
                                                 const std::vector<int64_t>& weights) {
  Graph graph;
  Graph::EdgeMap<int64_t> weight(graph);
  build(graph, weight, node_count, ends, weights);
  lemon::MaxWeightedPerfectMatching<Graph, Graph::EdgeMap<int64_t>> solver(graph, weight);
  if (!solver.run()) return {};
  return mates(graph, solver, node_count);
}

}  // namespace quadify::detail
