// Pairing the greedy pairing's leftover triangles through alternating paths (`--pairing repair`).
#pragma once

#include <vector>

#include "quadify/control.hpp"
#include "quadify/mesh.hpp"
#include "quadify/pairing.hpp"

namespace quadify {

// Bounds of the alternating-path searches, in triangles scanned or settled (taken from a search's queue).
struct RepairLimits {
  int max_phases = 32;          // many-source augmenting phases (each scans every triangle at most once)
  size_t first_tree = 64;       // triangles a tree may scan in the first phase, ×4 each phase after
  double augment_budget = 1.0;  // all augmenting phases together scan at most this × triangle count
  double max_path_cost =
      2.0;  // an augmenting path may raise the total score by at most this (a quad scores 0.3 on average)
  double leftover_target = 0.005;  // … unless more than this fraction of the triangles would stay: then dearer too
  size_t budget_floor = 1 << 15;   // … plus this many (small meshes run every phase)
  // A phase after the first ends the bounded round (the one with max_path_cost) once it has scanned yield_sample
  // triangles for fewer than one path per scans_per_path of them, if at most leftover_target of the triangles stays:
  // on large meshes the late phases reach far for few paths (docs/PERFORMANCE.md, repair12c). scans_per_path 0: no
  // such end.
  size_t yield_sample = 1 << 15;
  size_t scans_per_path = 256;
  size_t max_settled_per_move = 256;  // per leftover moved to the boundary (0: no moves)
  // A leftover moves to the boundary only if that raises the total score by at most this, unless it is the lone
  // triangle of a region left with an odd number of them, which moves whatever it costs.
  double max_move_cost = 0;
  double move_budget = 0.25;  // all moves together settle at most this × triangle count
  // A leftover more than this many candidate sides from the boundary is not moved: within max_settled_per_move its
  // move reaches about a disc of 20 sides around it and fails (docs/PERFORMANCE.md, repair12c, for the counts).
  size_t move_reach = 64;
  // A mesh not in spatial order is sorted into it for the searches when greedy leaves more than this fraction of its
  // triangles and it has at least sort_from_triangles of them (else they run in its own order: a smaller mesh sits in
  // the caches whatever its order, as the pipeline's kMinTrianglesInSpatialOrder says). The pairs are the same either
  // way.
  double sort_leftovers = 1.0 / 64;
  size_t sort_from_triangles = size_t{1} << 15;

  // No cost bound and no search budget (augment_budget +∞, phases without limit): the result has maximum
  // cardinality, as many quads as `--pairing optimal`, at the price of the long paths to the last leftovers
  // (`--repair-max-cost inf`).
  static RepairLimits unbounded();
};

// Starting from `greedy` (which it consumes), pairs leftover triangles two at a time along alternating paths
// of candidate pairs, found by a bounded Dijkstra on the increase in total score grown from
// all leftovers at once, through blossoms (Edmonds' search in forest form, in phases like Hopcroft–Karp); a path
// that would raise the total score by more than `max_path_cost` is not taken. Then moves leftovers to the boundary
// of their region along the cheapest even alternating path found within max_settled_per_move (those within
// move_reach of it, in Z order): in a region left with an odd number of triangles (one must stay) and none of them on
// its boundary, the first that can move, whatever it costs; every other only where the move raises the total score by
// at most max_move_cost (a move adds no quad and turns every pair on its way). Only
// candidate pairs are ever formed, so every quad stays strictly convex, and the result never has fewer pairs than
// `greedy`. With max_path_cost infinite and budgets that are not reached, the pairing has maximum cardinality.
// The searches take their roots and break their ties in the core's spatial order of the triangles (a Z curve), and
// run in it: the pipeline's planar meshes are in it already (`in_spatial_order`); another mesh is renumbered into it
// when greedy leaves many triangles (RepairLimits::sort_leftovers), else searched in its own numbering, with the
// same result. They are sequential; building their graph runs on up to `threads` threads (0: all cores). Deterministic,
// and the same for any thread count. If `control` asks to stop, returns the (valid) pairing reached so far; the caller
// checks `control.cancelled`.
Pairing repair_pairing(const TriMesh& mesh, const TriAdjacency& adjacency, const std::vector<Candidate>& candidates,
                       Pairing greedy, const RunControl& control = {}, const RepairLimits& limits = {}, int threads = 0,
                       bool in_spatial_order = false);

}  // namespace quadify
