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
// Alternating paths, and the single-source search that moves a leftover to the boundary.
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
// Blossoms are ignored (the issue asks for the heuristic, not Edmonds): each triangle is settled once, and a
// path that would hold both triangles of a pair as outer (an odd cycle) is skipped where it would be used.
// (Crossing each pair in one direction only, which needs no check, found far fewer paths: 1338 → 72 left
// instead of → 12 on a 94k-triangle gmsh plate.) Ties in the heap break on triangle index: deterministic.

class AlternatingSearch {
 public:
  struct Found {
    int32_t last = kNone;  // the path's last outer triangle
    double cost = 0;       // true change of the total score
  };

  AlternatingSearch(const CandidateGraph& graph, Pairing& pairing)
      : g_(graph),
        p_(pairing),
        n_(pairing.mate.size()),
        settled_(n_, 0),
        touched_flag_(n_, 0),
        on_path_(n_, 0),
        best_(n_, kNoCandidate),
        pred_(n_, kNone),
        mate_score_(n_, 0) {
    for (size_t t = 0; t < n_; ++t)
      if (p_.mate[t] != kNone) mate_score_[t] = g_.score(static_cast<Index>(t), static_cast<Index>(p_.mate[t]));
  }

  // Searches from leftover u for the first outer boundary triangle (u excluded) settled in shifted-cost order
  // whose path is simple, settling at most `limit` triangles; `settled_count` gets how many it settled.
  Found search_boundary(Index u, size_t limit, size_t& settled_count) {
    Found found;
    settled_count = 0;
    const auto& neighbor = g_.adjacency.neighbor;
    push({0, 0, u, kNone});
    while (!heap_.empty() && settled_count < limit) {
      const Entry e = heap_.top();
      heap_.pop();
      const Index o = e.node;
      if (settled_[o]) continue;
      settled_[o] = 1;
      pred_[o] = e.from;
      ++settled_count;
      if (o != u && g_.boundary[o] && simple_path(static_cast<int32_t>(o))) {
        found = {static_cast<int32_t>(o), e.cost};
        break;
      }
      for (int k = 0; k < 3; ++k) {
        const double s = g_.side_score[3 * o + k];
        const int32_t y = neighbor[o][k];
        if (s == kNoCandidate || y == p_.mate[o] || y == static_cast<int32_t>(u)) continue;
        const int32_t y_mate = p_.mate[y];
        if (y_mate == kNone || settled_[y_mate] || y_mate == static_cast<int32_t>(o)) continue;
        const double change = s - mate_score_[y];
        const double key = e.key + change + g_.shift;
        if (key < best_[y_mate]) push({key, e.cost + change, Index(y_mate), int32_t(o)});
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
    bool operator>(const Entry& o) const {
      if (key != o.key) return key > o.key;
      if (node != o.node) return node > o.node;
      return from > o.from;
    }
  };

  void push(const Entry& e) {
    if (!touched_flag_[e.node]) {
      touched_flag_[e.node] = 1;
      touched_.push_back(e.node);
    }
    best_[e.node] = e.key;
    heap_.push(e);
  }

  // Whether the path back from outer triangle `last` visits each triangle once: it does not when it holds
  // both triangles of a pair as outer (an odd cycle, a blossom this search does not shrink).
  bool simple_path(int32_t last) {
    bool simple = true;
    for (int32_t o = last; o != kNone; o = pred_[o]) {
      if (on_path_[o]) simple = false;
      on_path_[o] = 1;
      if (p_.mate[o] != kNone) {
        if (on_path_[p_.mate[o]]) simple = false;
        on_path_[p_.mate[o]] = 1;
      }
    }
    for (int32_t o = last; o != kNone; o = pred_[o]) {
      on_path_[o] = 0;
      if (p_.mate[o] != kNone) on_path_[p_.mate[o]] = 0;
    }
    return simple;
  }

  void pair(int32_t a, int32_t b) {
    p_.mate[a] = b;
    p_.mate[b] = a;
    mate_score_[a] = mate_score_[b] = g_.score(Index(a), Index(b));
  }

  const CandidateGraph& g_;
  Pairing& p_;
  size_t n_;
  std::vector<uint8_t> settled_, touched_flag_, on_path_;
  std::vector<double> best_;  // least shifted cost pushed for an outer triangle in this search
  std::vector<int32_t> pred_;
  std::vector<double> mate_score_;
  std::vector<Index> touched_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
};

// ---------------------------------------------------------------------------------------------------------
// Augmenting paths from all leftovers at once.
//
// One alternating tree per leftover (its root), all grown by one Dijkstra over the same shifted step costs as
// AlternatingSearch. Two trees meet where an outer triangle of one is a candidate neighbour of an outer
// triangle of the other: the augmenting path root – … – x – y – … – root′ costs (shifted) the two depths plus
// score(x, y) + shift, and such meetings are taken from the same heap, cheapest first. Taking one turns the
// pairs of both paths and retires both trees (their triangles stay settled, so no other path crosses them);
// other trees are untouched, as every triangle belongs to one tree. A phase runs until the heap is empty; the
// next phase starts afresh from the leftovers still unpaired, until a phase augments nothing. Paths that
// would hold both triangles of a pair (a blossom) are skipped, as in AlternatingSearch. This is the many-
// source form of the per-leftover search: the searches stop when trees meet, so a phase settles each
// triangle at most once, where one search per leftover re-explores the same region for every far leftover.

class AugmentingForest {
 public:
  AugmentingForest(const CandidateGraph& graph, Pairing& pairing)
      : g_(graph),
        p_(pairing),
        n_(pairing.mate.size()),
        root_(n_, kNone),
        pred_(n_, kNone),
        key_(n_, 0),
        cost_(n_, 0),
        best_(n_, kNoCandidate),
        on_path_(n_, 0),
        retired_(n_, 0),
        tree_size_(n_, 0),
        mate_score_(n_, 0) {
    for (size_t t = 0; t < n_; ++t)
      if (p_.mate[t] != kNone) mate_score_[t] = g_.score(static_cast<Index>(t), static_cast<Index>(p_.mate[t]));
  }

  // One phase from `leftovers` (those still unpaired), each tree settling at most `tree_cap` triangles, all
  // together at most `budget` (counted into `settled`). Returns the number of augmentations; false in `keep_going`
  // stops it early.
  template <typename KeepGoing>
  size_t phase(const std::vector<Index>& leftovers, size_t tree_cap, size_t budget, size_t& settled,
               KeepGoing&& keep_going) {
    std::fill(root_.begin(), root_.end(), kNone);
    std::fill(best_.begin(), best_.end(), kNoCandidate);
    heap_ = {};
    for (Index u : leftovers) {
      if (p_.mate[u] != kNone) continue;
      retired_[u] = 0;
      tree_size_[u] = 0;
      push({0, 0, u, kNone, static_cast<int32_t>(u), kNone});
    }
    size_t augmented = 0;
    const auto& neighbor = g_.adjacency.neighbor;
    for (size_t pops = 1; !heap_.empty() && settled < budget; ++pops) {
      if (pops % RunControl::kPollInterval == 0 && !keep_going()) break;
      const Entry e = heap_.top();
      heap_.pop();
      if (retired_[e.root]) continue;
      if (e.meet != kNone) {  // trees of e.root (at e.node) and of root_[e.meet] (at e.meet) meet
        const int32_t other = root_[e.meet];
        if (retired_[other] || !disjoint_simple(e.node, e.meet)) continue;
        augment(e.node, e.meet);
        retired_[e.root] = retired_[other] = 1;
        ++augmented;
        continue;
      }
      const Index o = e.node;
      if (root_[o] != kNone || tree_size_[e.root] >= tree_cap) continue;
      ++tree_size_[e.root];
      root_[o] = e.root;
      pred_[o] = e.from;
      key_[o] = e.key;
      cost_[o] = e.cost;
      ++settled;
      for (int k = 0; k < 3; ++k) {
        const double s = g_.side_score[3 * o + k];
        const int32_t y = neighbor[o][k];
        if (s == kNoCandidate || y == p_.mate[o]) continue;
        if (root_[y] != kNone) {  // an outer triangle already: a meeting if it is another live tree's
          if (root_[y] != e.root && !retired_[root_[y]]) {
            push({e.key + key_[y] + s + g_.shift, e.cost + cost_[y] + s, o, kNone, e.root, y});
          }
          continue;
        }
        const int32_t y_mate = p_.mate[y];
        if (y_mate == kNone || root_[y_mate] != kNone) continue;  // a leftover not yet settled meets us later
        const double change = s - mate_score_[y];
        const double key = e.key + change + g_.shift;
        if (key < best_[y_mate]) {
          push({key, e.cost + change, static_cast<Index>(y_mate), static_cast<int32_t>(o), e.root, kNone});
        }
      }
    }
    return augmented;
  }

 private:
  struct Entry {
    double key;   // shifted cost, the heap's order
    double cost;  // true cost
    Index node;
    int32_t from;  // outer: the previous outer triangle
    int32_t root;  // the tree
    int32_t meet;  // a meeting: the other tree's outer triangle; kNone for an outer triangle
    bool operator>(const Entry& o) const {
      if (key != o.key) return key > o.key;
      if (node != o.node) return node > o.node;
      if (meet != o.meet) return meet > o.meet;
      return from > o.from;
    }
  };

  void push(const Entry& e) {
    if (e.meet == kNone) best_[e.node] = e.key;
    heap_.push(e);
  }

  // Whether the two paths back from outer triangles a and b visit each triangle once between them.
  bool disjoint_simple(int32_t a, int32_t b) {
    bool ok = true;
    auto mark = [&](int32_t start, uint8_t value) {
      for (int32_t o = start; o != kNone; o = pred_[o]) {
        for (int32_t t : {o, p_.mate[o]}) {
          if (t == kNone) continue;
          if (value && on_path_[t]) ok = false;
          on_path_[t] = value;
        }
      }
    };
    mark(a, 1);
    mark(b, 1);
    mark(a, 0);
    mark(b, 0);
    return ok;
  }

  // Turns the pairs along root – … – a – b – … – root′: a and b become a pair, and so on down both paths.
  void augment(int32_t a, int32_t b) {
    const int32_t b_old = p_.mate[b];
    flip(a, b);
    if (pred_[b] != kNone) flip(pred_[b], b_old);
    ++p_.pairs;
  }

  void flip(int32_t cur, int32_t partner) {
    for (;;) {
      const int32_t old = p_.mate[cur];
      pair(cur, partner);
      if (pred_[cur] == kNone) break;
      partner = old;
      cur = pred_[cur];
    }
  }

  void pair(int32_t a, int32_t b) {
    p_.mate[a] = b;
    p_.mate[b] = a;
    mate_score_[a] = mate_score_[b] = g_.score(Index(a), Index(b));
  }

  const CandidateGraph& g_;
  Pairing& p_;
  size_t n_;
  std::vector<int32_t> root_;  // the tree of a settled outer triangle, kNone if not settled
  std::vector<int32_t> pred_;
  std::vector<double> key_, cost_, best_;
  std::vector<uint8_t> on_path_, retired_;
  std::vector<size_t> tree_size_;  // per root
  std::vector<double> mate_score_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
};

}  // namespace

Pairing repair_pairing(const TriMesh& mesh, const TriAdjacency& adjacency, const std::vector<Candidate>& candidates,
                       Pairing greedy, const RunControl& control, const RepairLimits& limits) {
  Pairing pairing = std::move(greedy);
  const size_t n = pairing.mate.size();
  if (2 * pairing.pairs == n) return pairing;  // nothing left over: skip building the search's arrays
  const CandidateGraph graph = candidate_graph(mesh, adjacency, candidates);
  size_t budget = static_cast<size_t>(limits.augment_budget * static_cast<double>(n)) + limits.budget_floor;

  // Phase 1: augmenting paths from all leftovers at once, phase after phase while one augments.
  std::vector<Index> leftovers;
  for (size_t t = 0; t < n; ++t)
    if (pairing.mate[t] == kNone) leftovers.push_back(static_cast<Index>(t));
  {
    AugmentingForest forest(graph, pairing);
    bool stopped = false;
    auto keep_going = [&] {
      stopped = stopped || !control.keep_going(Stage::kPairing, pairing.pairs, n / 2);
      return !stopped;
    };
    // Trees may grow to first_tree triangles in the first phase, ×4 each phase after: the many near leftovers
    // pair cheaply, and only the few far ones left pay for wide trees.
    size_t cap = limits.first_tree;
    for (int phase = 0; phase < limits.max_phases && budget > 0 && leftovers.size() > 1; ++phase) {
      size_t settled = 0;
      const size_t augmented = forest.phase(leftovers, cap, budget, settled, keep_going);
      budget -= std::min(budget, settled);
      if (stopped) return pairing;
      if (augmented == 0 && cap >= n) break;
      std::erase_if(leftovers, [&](Index t) { return pairing.mate[t] != kNone; });
      if (cap < n) cap *= 4;  // no further once a tree may cover the mesh (and never overflowing)
    }
  }
  std::erase_if(leftovers, [&](Index t) { return pairing.mate[t] != kNone || graph.boundary[t]; });
  if (leftovers.empty()) return pairing;
  AlternatingSearch search(graph, pairing);
  budget = static_cast<size_t>(limits.move_budget * static_cast<double>(n)) + limits.budget_floor;

  // Phase 2: a triangle still left over (the odd one of a region, or one no path reached) is moved to the
  // boundary of its region, where a lone triangle disturbs the quad mesh least: along the even alternating
  // path of least shifted cost to a boundary triangle (the nearest, cheapest first). The move is made whatever
  // its (small) score change, since a leftover inside the mesh costs more in quality than the score says (it
  // makes irregular vertices inside); a leftover already on the boundary stays.
  for (size_t i = 0; i < leftovers.size() && budget > 0; ++i) {
    if (i % 256 == 0 && !control.keep_going(Stage::kPairing, leftovers.size() + i, 2 * leftovers.size()))
      return pairing;
    const Index u = leftovers[i];
    if (pairing.mate[u] != kNone || graph.boundary[u]) continue;
    size_t settled = 0;
    const auto found = search.search_boundary(u, std::min(limits.max_settled_per_move, budget), settled);
    budget -= std::min(budget, settled);
    if (found.last != kNone) search.move(found);
    search.reset();
  }
  return pairing;
}

}  // namespace quadify
