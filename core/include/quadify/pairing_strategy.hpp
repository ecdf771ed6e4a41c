// One signature for every pairing strategy, and the table of them: a new strategy is its own file, a value of
// PairingStrategy and one line in pairing_strategies().
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/mesh.hpp"
#include "quadify/pairing.hpp"

namespace quadify {

// What a strategy gets: the validated mesh, its adjacency, the candidates sorted by sort_candidates, and the
// options that concern pairing.
struct PairingInput {
  const TriMesh& mesh;
  const TriAdjacency& adjacency;
  const std::vector<Candidate>& sorted;
  double repair_max_path_cost = 2.0;  // ConvertOptions::repair_max_path_cost
  const RunControl& control;
  int threads = 0;
  // Empty: the mesh is numbered as the input. Else the pipeline put it in spatial order (the core's Z order) and
  // triangle t is input triangle input_triangle[t]: a strategy whose result depends on numbering reads the input's.
  std::span<const Index> input_triangle = {};
};

// What it gives back. Unless all_candidates (every pair is known to be a candidate), the pipeline checks every pair,
// so that no strategy can emit an invalid quad.
struct PairingResult {
  Pairing pairing;
  bool all_candidates = false;
};

using PairingFunction = PairingResult (*)(const PairingInput&);

struct PairingStrategyInfo {
  std::string_view name;  // the CLI's and the messages' name of it
  PairingStrategy strategy;
  PairingFunction run;
  std::string_view summary;  // one line for help texts
};

// Every strategy, in the order the help texts list them.
std::span<const PairingStrategyInfo> pairing_strategies();
// The entry of a strategy, or nullptr for a value that names none.
const PairingStrategyInfo* find_pairing_strategy(PairingStrategy strategy);

// The three strategies behind the one signature (defined beside each algorithm).
PairingResult greedy_strategy(const PairingInput& input);   // pairing.cpp: Figure 6
PairingResult repair_strategy(const PairingInput& input);   // repair.cpp: greedy, then alternating paths
PairingResult optimal_strategy(const PairingInput& input);  // matching.cpp: minimum-score maximum matching

}  // namespace quadify
