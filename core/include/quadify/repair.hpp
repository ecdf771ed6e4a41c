// Pairing the greedy pairing's leftover triangles through alternating paths (`--pairing repair`).
#pragma once

#include <vector>

#include "quadify/control.hpp"
#include "quadify/mesh.hpp"
#include "quadify/pairing.hpp"

namespace quadify {

// Bounds of the alternating-path searches, in triangles settled (popped from the search's heap).
struct RepairLimits {
  size_t first_settled = 64;        // per leftover, first attempt
  size_t max_settled = 16384;       // per leftover, after growing ×8 each time nothing was found
  size_t budget_per_triangle = 16;  // all searches together settle at most this × triangle count (+ max_settled)
};

// Starting from `greedy` (which it consumes), pairs leftover triangles two at a time along alternating paths
// of candidate pairs found by a bounded Dijkstra search on the increase in total score, leftovers in index
// order; then moves each triangle still left over to the region's boundary along the cheapest even alternating
// path found, when one is within the bound. Only candidate pairs are ever formed, so every quad stays strictly
// convex, and the result never has fewer pairs than `greedy`. Single-threaded and deterministic. If
// `control` asks to stop, returns the (valid) pairing reached so far; the caller checks `control.cancelled`.
Pairing repair_pairing(const TriMesh& mesh, const TriAdjacency& adjacency, const std::vector<Candidate>& candidates,
                       Pairing greedy, const RunControl& control = {}, const RepairLimits& limits = {});

}  // namespace quadify
