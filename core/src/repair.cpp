#include "quadify/repair.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace quadify {
namespace {

constexpr double kNoCandidate = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------------------
// The candidate graph as scores per triangle side.

struct CandidateGraph {
  const TriAdjacency& adjacency;
  std::vector<double> side_score;  // [3t + k]: score of the quad with the neighbour across side k, or kNoCandidate
  std::vector<uint8_t> boundary;   // per triangle: a side on the domain boundary or on a region border
  double shift = 0;                // max − min score: makes every search step non-negative

  double score(Index t, Index neighbour) const {
    for (int k = 0; k < 3; ++k)
      if (adjacency.neighbor[t][k] == static_cast<int32_t>(neighbour)) return side_score[3 * t + k];
    return kNoCandidate;
  }
};

CandidateGraph candidate_graph(const TriMesh& mesh, const TriAdjacency& adjacency,
                               const std::vector<Candidate>& candidates) {
  const size_t n = adjacency.neighbor.size();
  CandidateGraph g{adjacency, std::vector<double>(3 * n, kNoCandidate), std::vector<uint8_t>(n, 0), 0};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Candidate& c : candidates) {
    for (int k = 0; k < 3; ++k) {
      if (adjacency.neighbor[c.t0][k] == static_cast<int32_t>(c.t1)) g.side_score[3 * c.t0 + k] = c.score;
      if (adjacency.neighbor[c.t1][k] == static_cast<int32_t>(c.t0)) g.side_score[3 * c.t1 + k] = c.score;
    }
    lo = std::min(lo, c.score);
    hi = std::max(hi, c.score);
  }
  if (!candidates.empty()) g.shift = hi - lo;
  const bool has_regions = !mesh.regions.empty();
  for (size_t t = 0; t < n; ++t) {
    for (int32_t nb : adjacency.neighbor[t]) {
      if (nb == kNone || (has_regions && mesh.regions[t] != mesh.regions[nb])) g.boundary[t] = 1;
    }
  }
  return g;
}

// ---------------------------------------------------------------------------------------------------------
// Alternating-path search.
//
// "Outer" triangles are those an alternating path from the source u reaches at an even step: u itself, and
// the old mate y' of every triangle y the path enters across a non-pair candidate edge. Stepping from outer x
// across candidate x–y to y' = mate(y) replaces the pair y–y' by x–y and changes the total score by
// score(x, y) − score(y, y'), which may be negative. Dijkstra needs non-negative steps, so each step costs that
// change plus `shift` = max − min score (≥ 0): a path of k steps is ranked by its true cost + k·shift. We chose
// this over a label-correcting search on the true cost because it keeps the plain O(m log m) Dijkstra with a
// hard bound on settled triangles, and the length penalty it adds prefers short paths, which disturb fewer
// quads (an augmenting path always adds one pair, so ranking by length too does not trade away pairs).
//
// Blossoms are ignored (the issue asks for the heuristic, not Edmonds): a pair is crossed in one direction
// only — once either of its triangles is settled as outer, the other never is — so a path never visits a
// triangle twice. Ties in the heap break on triangle index, so the search is deterministic.

class AlternatingSearch {
 public:
  enum class Goal { kLeftover, kBoundary };
  struct Found {
    int32_t last = kNone;    // the path's last outer triangle
    int32_t target = kNone;  // kLeftover: the leftover triangle reached from `last`
    double cost = 0;         // true change of the total score
  };

  AlternatingSearch(const CandidateGraph& graph, Pairing& pairing)
      : g_(graph),
        p_(pairing),
        n_(pairing.mate.size()),
        settled_(n_, 0),
        touched_flag_(n_, 0),
        best_(n_, kNoCandidate),
        pred_(n_, kNone),
        mate_score_(n_, 0) {
    for (size_t t = 0; t < n_; ++t)
      if (p_.mate[t] != kNone) mate_score_[t] = g_.score(static_cast<Index>(t), static_cast<Index>(p_.mate[t]));
  }

  // Searches from leftover u, settling at most `limit` triangles; `settled_count` gets how many it settled.
  // kLeftover: the first leftover reached in shifted-cost order. kBoundary: among the settled outer boundary
  // triangles (u excluded), the one of least true cost (ties: smaller index).
  Found search(Index u, Goal goal, size_t limit, size_t& settled_count) {
    Found found;
    settled_count = 0;
    const auto& neighbor = g_.adjacency.neighbor;
    push({0, 0, u, kNone, false});
    while (!heap_.empty() && settled_count < limit) {
      const Entry e = heap_.top();
      heap_.pop();
      if (e.target) {
        found = {e.from, static_cast<int32_t>(e.node), e.cost};
        break;
      }
      const Index o = e.node;
      if (settled_[o] || (p_.mate[o] != kNone && settled_[p_.mate[o]])) continue;
      settled_[o] = 1;
      pred_[o] = e.from;
      ++settled_count;
      if (goal == Goal::kBoundary && o != u && g_.boundary[o] &&
          (found.last == kNone || e.cost < found.cost || (e.cost == found.cost && o < Index(found.last)))) {
        found = {static_cast<int32_t>(o), kNone, e.cost};
      }
      for (int k = 0; k < 3; ++k) {
        const double s = g_.side_score[3 * o + k];
        const int32_t y = neighbor[o][k];
        if (s == kNoCandidate || y == p_.mate[o] || y == static_cast<int32_t>(u)) continue;
        const int32_t y_mate = p_.mate[y];
        if (y_mate == kNone) {
          if (goal == Goal::kLeftover) push({e.key + s + g_.shift, e.cost + s, Index(y), int32_t(o), true});
          continue;
        }
        if (settled_[y] || settled_[y_mate]) continue;
        const double change = s - mate_score_[y];
        const double key = e.key + change + g_.shift;
        if (key < best_[y_mate]) push({key, e.cost + change, Index(y_mate), int32_t(o), false});
      }
    }
    return found;
  }

  // Clears the scratch state of the last search.
  void reset() {
    for (Index t : touched_) {
      settled_[t] = touched_flag_[t] = 0;
      best_[t] = kNoCandidate;
    }
    touched_.clear();
    heap_ = {};
  }

  // Augments along the path to found.target: u and found.target become paired, every pair on the way turns.
  void augment(const Found& found) {
    int32_t cur = found.last, partner = found.target;
    for (;;) {
      const int32_t old = p_.mate[cur];
      pair(cur, partner);
      if (pred_[cur] == kNone) break;  // cur is the source
      partner = old;
      cur = pred_[cur];
    }
    ++p_.pairs;
  }

  // Moves the source's leftover status to found.last: every pair on the way turns, found.last is left over.
  void move(const Found& found) {
    int32_t cur = found.last;
    int32_t m = p_.mate[cur];
    p_.mate[cur] = kNone;
    while (pred_[cur] != kNone) {
      const int32_t p = pred_[cur];
      const int32_t next = p_.mate[p];
      pair(p, m);
      m = next;
      cur = p;
    }
  }

 private:
  struct Entry {
    double key;   // shifted cost, the heap's order
    double cost;  // true cost
    Index node;
    int32_t from;
    bool target;
    bool operator>(const Entry& o) const {
      if (key != o.key) return key > o.key;
      if (node != o.node) return node > o.node;
      return from > o.from;
    }
  };

  void push(const Entry& e) {
    if (!e.target) {
      if (!touched_flag_[e.node]) {
        touched_flag_[e.node] = 1;
        touched_.push_back(e.node);
      }
      best_[e.node] = e.key;
    }
    heap_.push(e);
  }

  void pair(int32_t a, int32_t b) {
    p_.mate[a] = b;
    p_.mate[b] = a;
    mate_score_[a] = mate_score_[b] = g_.score(Index(a), Index(b));
  }

  const CandidateGraph& g_;
  Pairing& p_;
  size_t n_;
  std::vector<uint8_t> settled_, touched_flag_;
  std::vector<double> best_;  // least shifted cost pushed for an outer triangle in this search
  std::vector<int32_t> pred_;
  std::vector<double> mate_score_;
  std::vector<Index> touched_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
};

}  // namespace

Pairing repair_pairing(const TriMesh& mesh, const TriAdjacency& adjacency, const std::vector<Candidate>& candidates,
                       Pairing greedy, const RunControl& control, const RepairLimits& limits) {
  Pairing pairing = std::move(greedy);
  const size_t n = pairing.mate.size();
  const CandidateGraph graph = candidate_graph(mesh, adjacency, candidates);
  AlternatingSearch search(graph, pairing);
  size_t budget = limits.budget_per_triangle * n + limits.max_settled;
  auto spend = [&](size_t settled) { budget -= std::min(budget, settled); };

  // Phase 1: pair leftovers two at a time, in index order; the bound grows ×8 while nothing is found.
  std::vector<Index> leftovers;
  for (size_t t = 0; t < n; ++t)
    if (pairing.mate[t] == kNone) leftovers.push_back(static_cast<Index>(t));
  for (size_t i = 0; i < leftovers.size() && budget > 0; ++i) {
    if (i % 256 == 0 && !control.keep_going(Stage::kPairing, i, 2 * leftovers.size())) return pairing;
    const Index u = leftovers[i];
    if (pairing.mate[u] != kNone) continue;  // paired as the far end of an earlier path
    for (size_t limit = limits.first_settled; budget > 0; limit *= 8) {
      size_t settled = 0;
      const auto found = search.search(u, AlternatingSearch::Goal::kLeftover, std::min(limit, budget), settled);
      spend(settled);
      const bool exhausted = settled < std::min(limit, budget);  // nothing more to reach: growing cannot help
      if (found.target != kNone) search.augment(found);
      search.reset();
      if (found.target != kNone || exhausted || limit >= limits.max_settled) break;
    }
  }

  // Phase 2: a triangle still left over (the odd one of a region, or one no path reached) is moved to the
  // boundary of its region, where a lone triangle disturbs the quad mesh least: along the even alternating
  // path of least true score change to an outer boundary triangle among those the bounded search settles.
  // The move is made whatever its (small) cost, since a leftover inside the mesh costs more in quality than
  // the score says; a leftover already on the boundary stays.
  for (size_t i = 0; i < leftovers.size() && budget > 0; ++i) {
    if (i % 256 == 0 && !control.keep_going(Stage::kPairing, leftovers.size() + i, 2 * leftovers.size()))
      return pairing;
    const Index u = leftovers[i];
    if (pairing.mate[u] != kNone || graph.boundary[u]) continue;
    size_t settled = 0;
    const auto found =
        search.search(u, AlternatingSearch::Goal::kBoundary, std::min(limits.max_settled, budget), settled);
    spend(settled);
    if (found.last != kNone) search.move(found);
    search.reset();
  }
  return pairing;
}

}  // namespace quadify
