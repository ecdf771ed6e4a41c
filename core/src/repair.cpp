#include "quadify/repair.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <optional>
#include <span>
#include <utility>

#include "parallel.hpp"
#include "quadify/pairing_strategy.hpp"
#include "repair/blossom_forest.hpp"
#include "repair/candidate_graph.hpp"
#include "spatial_order.hpp"

namespace quadify {

namespace {

using namespace repair_detail;

static_assert(RepairLimits{}.sort_from_triangles == detail::kMinTrianglesInSpatialOrder,
              "repair sorts a mesh from the size the pipeline orders one");

// From this many triangles the moves' breadth-first pass runs on a thread of its own (a thread costs about as much as
// the pass on a mesh of a few thousand triangles).
constexpr size_t kNearBesideFrom = 1 << 16;

// repair_pairing through `graph` (built from `pairing`, greedy's), which it updates.
// The leftovers that may move to the boundary (those not on it), in Z order, each with its region (numbered from 0)
// and whether that region keeps a lone one: it is left with an odd number of triangles, none of them on its
// boundary. Such a region's first leftover that moves moves whatever the cost; every other move only if it costs at
// most RepairLimits::max_move_cost: it adds no quad, and every pair on its way turns (on a remeshed lattice of
// squares +0.3 to +6.6 in total score a move; docs/QUALITY.md, "Repair's moves to the boundary").
struct MoveCandidates {
  std::vector<Index> nodes;
  std::vector<uint32_t> region;  // per node of `nodes`
  std::vector<uint8_t> lone;     // per region: it keeps a lone triangle, not yet on its boundary
};

MoveCandidates move_candidates(const CandidateGraph& graph, std::span<const int32_t> regions,
                               const std::vector<Index>& left) {
  std::vector<int32_t> ids;  // per leftover: its region's id
  for (Index t : left) ids.push_back(regions.empty() ? 0 : regions[graph.triangle(static_cast<int32_t>(t))]);
  std::vector<int32_t> distinct(ids);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<uint32_t> count(distinct.size(), 0);
  std::vector<uint8_t> on_boundary(distinct.size(), 0);
  MoveCandidates out;
  for (size_t i = 0; i < left.size(); ++i) {
    const auto r = static_cast<uint32_t>(std::lower_bound(distinct.begin(), distinct.end(), ids[i]) - distinct.begin());
    ++count[r];
    on_boundary[r] |= graph.boundary[left[i]];
    if (graph.boundary[left[i]]) continue;
    out.nodes.push_back(left[i]);
    out.region.push_back(r);
  }
  out.lone.resize(distinct.size());
  for (size_t r = 0; r < distinct.size(); ++r) out.lone[r] = count[r] % 2 == 1 && !on_boundary[r];
  return out;
}

void repair(const CandidateGraph& graph, std::span<const int32_t> regions, Pairing& pairing, const RunControl& control,
            const RepairLimits& limits, int threads) {
  const size_t n = pairing.mate.size();
  size_t budget = std::isfinite(limits.augment_budget)
                      ? static_cast<size_t>(limits.augment_budget * static_cast<double>(n)) + limits.budget_floor
                      : SIZE_MAX;

  // Augmenting paths from all leftovers at once, in rounds of phases.
  std::vector<Index> leftovers = graph.leftovers();
  {
    BlossomForest forest(graph, limits.max_path_cost, threads);
    // The triangles the moves to the boundary may start from (RepairLimits::move_reach): on a large mesh in Z order
    // with a second thread, found beside the searches, which run on this one (the pass reads only the graph). In a
    // mesh's own numbering the pass reads far and wide, so it runs after them, and only if a leftover is to move.
    const bool near_beside =
        threads != 1 && n > kNearBesideFrom && limits.max_settled_per_move > 0 && graph.nodes_in_z_order();
    std::future<std::vector<uint8_t>> near_later;
    if (near_beside)
      near_later = std::async(std::launch::async, [&] { return graph.near_boundary(limits.move_reach); });
    bool stopped = false;
    auto keep_going = [&] {
      stopped = stopped || !control.keep_going(Stage::kPairing, pairing.pairs, n / 2);
      return !stopped;
    };
    const auto target = static_cast<size_t>(limits.leftover_target * static_cast<double>(n));
    // Trees may scan first_tree triangles in the first phase, ×4 each phase after: the many near leftovers
    // pair cheaply, and only the few far ones left pay for wide trees. A round with a cost bound ends after a phase
    // that pairs under 1% of the leftovers it started from (on frontal meshes the later phases each cost a pass over
    // the mesh for a handful of paths), or during one after the first that yields under a path per scans_per_path
    // scans once at most the leftover target stays (RepairLimits::yield_sample). Without a bound, the round goes on
    // while phases pair (towards maximum cardinality) or until it has paired `max_paths`.
    auto round = [&](size_t round_budget, size_t max_paths, bool bounded) {
      size_t cap = limits.first_tree;
      for (int phase = 0; phase < limits.max_phases && round_budget > 0 && leftovers.size() > 1 && max_paths > 0;
           ++phase) {
        size_t scanned = 0;
        BlossomForest::YieldFloor floor;
        if (bounded && phase > 0) floor = {limits.yield_sample, limits.scans_per_path, target};
        const auto result = forest.phase(leftovers, cap, round_budget, max_paths, scanned, floor, keep_going);
        round_budget -= std::min(round_budget, scanned);
        max_paths -= std::min(max_paths, result.augmented);
        if (stopped) return;
        const size_t before = leftovers.size();
        std::erase_if(leftovers, [&](Index t) { return forest.paired(t); });
        if (result.augmented == 0 && !result.capped) return;  // a Hungarian forest: maximum cardinality
        if (bounded && 100 * result.augmented < before && phase > 0) return;
        if (result.poor_yield) return;
        if (cap < n) cap *= 4;  // no further once a tree may cover the mesh
      }
    };
    round(budget, SIZE_MAX, std::isfinite(limits.max_path_cost));
    // Where the cost bound left more than leftover_target of the triangles (frontal meshes, whose last
    // leftovers are far apart), dearer paths are taken too, until that fraction is reached.
    if (!stopped && leftovers.size() > std::max<size_t>(target, 1) && std::isfinite(limits.max_path_cost)) {
      forest.set_max_path_cost(std::numeric_limits<double>::infinity());
      round(budget, (leftovers.size() - target + 1) / 2, false);
    }
    if (stopped) {
      forest.write(pairing, threads);
      return;
    }
    // Then triangles still left over move to the boundary of their region, if they are not there already and not
    // too far from it (RepairLimits::move_reach): a region's lone one whatever it costs, the others where it is cheap
    // (move_candidates).
    std::erase_if(leftovers, [&](Index t) { return forest.paired(t); });
    MoveCandidates movable = move_candidates(graph, regions, leftovers);
    if (near_beside || !movable.nodes.empty()) {
      const std::vector<uint8_t> near = near_beside ? near_later.get() : graph.near_boundary(limits.move_reach);
      size_t kept = 0;
      for (size_t i = 0; i < movable.nodes.size(); ++i) {
        if (!near[movable.nodes[i]]) continue;
        movable.nodes[kept] = movable.nodes[i];
        movable.region[kept++] = movable.region[i];
      }
      movable.nodes.resize(kept);
      movable.region.resize(kept);
    }
    const size_t count = movable.nodes.size();
    budget = static_cast<size_t>(limits.move_budget * static_cast<double>(n)) + limits.budget_floor;
    for (size_t i = 0; i < count && budget > 0; ++i) {
      if (i % 256 == 0 && !control.keep_going(Stage::kPairing, count + i, 2 * count)) break;
      const Index t = movable.nodes[i];
      if (forest.paired(t)) continue;  // an earlier move ended there
      uint8_t& lone = movable.lone[movable.region[i]];
      const double max_cost = lone ? std::numeric_limits<double>::infinity() : limits.max_move_cost;
      size_t settled = 0;
      if (forest.move_to_boundary(static_cast<int32_t>(t), std::min(limits.max_settled_per_move, budget), max_cost,
                                  settled))
        lone = 0;
      budget -= std::min(budget, settled);
    }
    forest.write(pairing, threads);
  }
}

}  // namespace

RepairLimits RepairLimits::unbounded() {
  RepairLimits limits;
  limits.max_path_cost = std::numeric_limits<double>::infinity();
  limits.augment_budget = std::numeric_limits<double>::infinity();
  limits.max_phases = std::numeric_limits<int>::max();
  return limits;
}

Pairing repair_pairing(const TriMesh& mesh, const TriAdjacency& adjacency, const std::vector<Candidate>& candidates,
                       Pairing greedy, const RunControl& control, const RepairLimits& limits, int threads,
                       bool in_spatial_order) {
  const size_t n = greedy.mate.size();
  const size_t left = n - 2 * greedy.pairs;
  if (left == 0) return greedy;  // nothing left over: skip building the search's arrays
  // The graph reads greedy's pairs from `greedy` until the forest writes its own there, at the end.
  const std::span<const int32_t> mate = greedy.mate;
  // A mesh not in spatial order is sorted into it when greedy leaves many triangles: the searches then reach much
  // of the mesh, one neighbour after another. With few, they reach little, and its own order costs less than the
  // sort (on the 1M saddle, 0.6% left: ~13k triangles scanned); the roots and ties still go in Z order, by code.
  const bool sort = !in_spatial_order && n >= limits.sort_from_triangles &&
                    static_cast<double>(left) > limits.sort_leftovers * static_cast<double>(n);
  std::vector<Index> rank;
  if (sort) {
    const std::vector<Index> order = detail::triangle_order(mesh, threads);
    rank.resize(n);
    detail::for_each_block(n, threads, [&](size_t, size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) rank[order[i]] = static_cast<Index>(i);
    });
  }
  std::optional<detail::TriangleCodes> codes;
  if (!in_spatial_order && !sort) codes.emplace(mesh, threads);
  const CandidateGraph graph(mesh, adjacency, candidates, mate, std::move(rank), codes ? &*codes : nullptr, threads);
  repair(graph, mesh.regions, greedy, control, limits, threads);
  return greedy;
}

PairingResult repair_strategy(const PairingInput& input) {
  RepairLimits limits;
  if (std::isinf(input.repair_max_path_cost)) limits = RepairLimits::unbounded();
  limits.max_path_cost = input.repair_max_path_cost;
  PairingResult result;
  Pairing greedy = pair_greedy(input.mesh.triangles.size(), input.sorted);
  result.pairing = repair_pairing(input.mesh, input.adjacency, input.sorted, std::move(greedy), input.control, limits,
                                  input.threads, !input.input_triangle.empty());
  // Only candidates, by construction: greedy's pairs are, and the searches pair two triangles only across a side the
  // candidate graph holds (a candidate's). So the pipeline need not check them.
  result.all_candidates = true;
  return result;
}

}  // namespace quadify
