#include "lemon_matching.hpp"

#include <lemon/matching.h>
#include <lemon/smart_graph.h>
#include <pthread.h>

#include <algorithm>
#include <exception>
#include <functional>
#include <type_traits>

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

// LEMON extracts nested blossoms recursively, one frame per level, and a gmsh mesh of 1M triangles nests them
// deeply enough to overflow an 8 MB stack. The solver therefore runs on a thread of its own with a stack of
// 1 KiB per node (reserved address space; only what the recursion touches is committed). Returns false if the
// thread could not be made or the solver threw (bad_alloc); the caller then has no matching.
bool run_on_large_stack(int32_t node_count, const std::function<void()>& work) {
  struct Job {
    const std::function<void()>* work;
    bool ok = false;
  } job{&work};
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return false;
  const size_t stack = std::max<size_t>(size_t{16} << 20, size_t{1024} * static_cast<size_t>(node_count));
  pthread_attr_setstacksize(&attr, stack);
  pthread_t thread;
  auto body = [](void* arg) -> void* {
    Job* j = static_cast<Job*>(arg);
    try {
      (*j->work)();
      j->ok = true;
    } catch (...) {
      j->ok = false;
    }
    return nullptr;
  };
  const bool started = pthread_create(&thread, &attr, body, &job) == 0;
  pthread_attr_destroy(&attr);
  if (!started) return false;
  pthread_join(thread, nullptr);
  return job.ok;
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

// Builds the graph and runs LEMON's `Solver` on it (on the large stack); empty if the solver could not run or,
// for the perfect matching, found none.
template <template <typename, typename> class Solver>
std::vector<int32_t> solve(int32_t node_count, const std::vector<int32_t>& ends, const std::vector<int64_t>& weights) {
  Graph graph;
  Graph::EdgeMap<int64_t> weight(graph);
  build(graph, weight, node_count, ends, weights);
  std::vector<int32_t> mate;
  run_on_large_stack(node_count, [&] {
    Solver<Graph, Graph::EdgeMap<int64_t>> solver(graph, weight);
    if constexpr (std::is_void_v<decltype(solver.run())>) {
      solver.run();  // MaxWeightedMatching: fractionalInit() (a warm start from the fractional matching), start()
      mate = mates(graph, solver, node_count);
    } else if (solver.run()) {  // MaxWeightedPerfectMatching: false when there is none
      mate = mates(graph, solver, node_count);
    }
  });
  return mate;
}

}  // namespace

std::vector<int32_t> max_weight_matching(int32_t node_count, const std::vector<int32_t>& ends,
                                         const std::vector<int64_t>& weights) {
  std::vector<int32_t> mate = solve<lemon::MaxWeightedMatching>(node_count, ends, weights);
  if (mate.empty()) mate.assign(static_cast<size_t>(node_count), -1);
  return mate;
}

std::vector<int32_t> max_weight_perfect_matching(int32_t node_count, const std::vector<int32_t>& ends,
                                                 const std::vector<int64_t>& weights) {
  return solve<lemon::MaxWeightedPerfectMatching>(node_count, ends, weights);
}

}  // namespace quadify::detail
