#include "quadify/repair.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <array>
#include <utility>

namespace quadify {
namespace {

constexpr double kNoCandidate = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------------------
// The candidate graph, one packed record per triangle: the searches below read a triangle's candidate sides
// from one cache line (the scores in float: they rank paths, they are not the output).

struct Sides {
  std::array<int32_t, 3> to;  // the neighbour across side k when that pair is a candidate, else kNone
  std::array<float, 3> score;
};

struct CandidateGraph {
  std::vector<Sides> sides;
  std::vector<uint8_t> boundary;  // per triangle: a side on the domain boundary or on a region border
  double shift = 0;               // max − min score: makes every search step non-negative

  double score(int32_t t, int32_t neighbour) const {
    const Sides& s = sides[t];
    for (int k = 0; k < 3; ++k)
      if (s.to[k] == neighbour) return s.score[k];
    return kNoCandidate;
  }
};

CandidateGraph candidate_graph(const TriMesh& mesh, const TriAdjacency& adjacency,
                               const std::vector<Candidate>& candidates) {
  const size_t n = adjacency.neighbor.size();
  CandidateGraph g;
  g.sides.assign(n, Sides{{kNone, kNone, kNone}, {0, 0, 0}});
  g.boundary.assign(n, 0);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Candidate& c : candidates) {
    for (const auto& [t, other] : {std::pair{c.t0, c.t1}, std::pair{c.t1, c.t0}}) {
      for (int k = 0; k < 3; ++k) {
        if (adjacency.neighbor[t][k] != static_cast<int32_t>(other)) continue;
        g.sides[t].to[k] = static_cast<int32_t>(other);
        g.sides[t].score[k] = static_cast<float>(c.score);
      }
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
      if (p_.mate[t] != kNone) mate_score_[t] = g_.score(static_cast<int32_t>(t), p_.mate[t]);
  }

  // Searches from leftover u for the first outer boundary triangle (u excluded) settled in shifted-cost order
  // whose path is simple, settling at most `limit` triangles; `settled_count` gets how many it settled.
  Found search_boundary(Index u, size_t limit, size_t& settled_count) {
    Found found;
    settled_count = 0;
    push({0, 0, u, kNone});
    while (!heap_.empty() && settled_count < limit) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>{});
      const Entry e = heap_.back();
      heap_.pop_back();
      const Index o = e.node;
      if (settled_[o]) continue;
      settled_[o] = 1;
      pred_[o] = e.from;
      ++settled_count;
      if (o != u && g_.boundary[o] && simple_path(static_cast<int32_t>(o))) {
        found = {static_cast<int32_t>(o), e.cost};
        break;
      }
      const Sides& sides = g_.sides[o];
      for (int k = 0; k < 3; ++k) {
        const double s = sides.score[k];
        const int32_t y = sides.to[k];
        if (y == kNone || y == p_.mate[o] || y == static_cast<int32_t>(u)) continue;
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
    heap_.clear();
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
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>{});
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
    mate_score_[a] = mate_score_[b] = g_.score(a, b);
  }

  const CandidateGraph& g_;
  Pairing& p_;
  size_t n_;
  std::vector<uint8_t> settled_, touched_flag_, on_path_;
  std::vector<double> best_;  // least shifted cost pushed for an outer triangle in this search
  std::vector<int32_t> pred_;
  std::vector<double> mate_score_;
  std::vector<Index> touched_;
  std::vector<Entry> heap_;  // a binary heap whose storage is kept from one search to the next
};

// ---------------------------------------------------------------------------------------------------------
// A monotone bucket queue. Dijkstra's keys never fall below the key last taken, so entries go into buckets of
// a fixed width and come out bucket by bucket, first in, first out within one: a push or a pop is O(1), where
// a binary heap of the same entries costs a cache miss per level, and the order is Dijkstra's to within one
// width. Deterministic: the order depends on the keys and the order of pushes only.

template <typename T>
class BucketQueue {
 public:
  void reset(double width) {
    for (size_t b = current_; b < used_; ++b) buckets_[b].clear();
    width_ = width > 0 ? width : 1.0;
    current_ = head_ = used_ = 0;
  }

  void push(double key, const T& item) {
    const double scaled = key / width_;
    size_t b = scaled < static_cast<double>(kMaxBuckets) ? static_cast<size_t>(std::max(0.0, scaled)) : kMaxBuckets;
    b = std::max(b, current_);  // rounding may put a key a hair below the one taken last
    if (b >= buckets_.size()) buckets_.resize(b + 1);
    used_ = std::max(used_, b + 1);
    buckets_[b].push_back(item);
  }

  bool pop(T& out) {
    for (; current_ < used_; ++current_, head_ = 0) {
      std::vector<T>& bucket = buckets_[current_];
      if (head_ < bucket.size()) {
        out = bucket[head_++];
        return true;
      }
      bucket.clear();
    }
    return false;
  }

 private:
  static constexpr size_t kMaxBuckets = size_t{1} << 22;  // keys beyond share the last bucket
  std::vector<std::vector<T>> buckets_;
  double width_ = 1.0;
  size_t current_ = 0, head_ = 0, used_ = 0;
};

// ---------------------------------------------------------------------------------------------------------
// Augmenting paths from all leftovers at once, through blossoms.
//
// Edmonds' maximum-matching search in its forest form: one alternating tree per leftover (its root), all grown
// together in order of shifted cost, the step cost of AlternatingSearch (an inner triangle joins the tree
// across the cheapest step that reaches it: the step is queued and taken when it comes out, if no other tree
// has the triangle by then). Scanning outer x finds, across each candidate side x–y:
//  - y in no tree: a step to y, whose mate becomes outer; or, when y is unpaired, an augmenting path;
//  - y outer in the same tree, in another blossom: an odd cycle, shrunk into its base (the base of each
//    triangle is kept in a union–find, so a shrink costs the cycle's length, not a pass over the tree); its
//    inner triangles become outer and are scanned, and its outer ones get a parent across the closing side, so
//    that a path can leave the blossom at its base going either way round (Edmonds 1965);
//  - y outer in another live tree: a meeting, queued with key = both depths + score(x, y) + shift and taken
//    when it comes out, so that cheap augmenting paths go first.
// Taking a path turns the pairs along it and retires both trees (their triangles stay put, so no other path
// crosses them in this phase); other trees are untouched, as every triangle belongs to one tree. Trees that
// could not grow past a retired one try again in the next phase.
//
// A path is taken only if it raises the total score by at most `max_path_cost`. On structured (frontal) meshes
// the last leftovers are far apart and the paths joining them turn dozens of well-aligned quads: pairing every
// one of them raised mean e_d by half on a 100k plate while pairing 0.3% more triangles.

class BlossomForest {
 public:
  BlossomForest(const CandidateGraph& graph, const Pairing& pairing, double max_path_cost)
      : g_(graph), max_path_cost_(max_path_cost), node_(pairing.mate.size()), stamp_(pairing.mate.size(), 0) {
    for (size_t t = 0; t < node_.size(); ++t) {
      Node& d = node_[t];
      d.mate = pairing.mate[t];
      d.base = static_cast<int32_t>(t);
      if (d.mate != kNone) d.mate_score = static_cast<float>(g_.score(static_cast<int32_t>(t), d.mate));
    }
  }

  bool paired(Index t) const { return node_[t].mate != kNone; }

  // Writes the pairing reached into `out` (which started as the one given to the constructor).
  void write(Pairing& out) const {
    for (size_t t = 0; t < node_.size(); ++t) out.mate[t] = node_[t].mate;
    out.pairs += augmented_;
  }

  struct PhaseResult {
    size_t augmented = 0;
    bool capped = false;  // a tree reached tree_cap, or the phase ran out of budget
    bool stopped = false;
  };

  // One phase from the unpaired triangles among `roots`; each tree scans at most `tree_cap` outer triangles (no
  // limit from 2^16 − 1 up), the phase at most `budget` (counted into `scanned`). False from `keep_going` stops it.
  template <typename KeepGoing>
  PhaseResult phase(const std::vector<Index>& roots, size_t tree_cap, size_t budget, size_t& scanned,
                    KeepGoing&& keep_going) {
    PhaseResult result;
    queue_.reset(g_.shift / 8);
    for (Index u : roots) {
      if (node_[u].mate == kNone) make_outer(static_cast<int32_t>(u), static_cast<int32_t>(u), 0, 0);
    }
    const float shift = static_cast<float>(g_.shift);
    const bool per_tree_cap = tree_cap < UINT16_MAX;  // a wider cap is none: Node::tree_scans is 16 bits
    Entry e;
    for (size_t pops = 1; queue_.pop(e); ++pops) {
      if (pops % RunControl::kPollInterval == 0 && !keep_going()) {
        result.stopped = true;
        break;
      }
      if (e.kind == Kind::kMeet) {  // outer e.from of one tree, outer e.node of another
        Node &rx = node_[node_[e.from].tree], &ry = node_[node_[e.node].tree];
        if (rx.retired || ry.retired) continue;
        rx.retired = ry.retired = 1;
        augment_meeting(e.from, e.node);
        ++result.augmented;
        continue;
      }
      if (e.kind == Kind::kStep) {  // inner e.node reached from outer e.from, unless a tree has it now
        const Node& from = node_[e.from];
        Node& to = node_[e.node];
        const int32_t r = from.tree;
        if (node_[r].retired || to.tree != kNone) continue;
        join(e.node, r);
        to.parent = e.from;
        if (to.mate == kNone) {  // an unpaired triangle outside every tree (not a root): a path
          node_[r].retired = 1;
          augment_from(e.node);
          ++result.augmented;
          continue;
        }
        const float change = g_.sides[e.from].score[e.side] - to.mate_score;
        make_outer(to.mate, r, from.key + change + shift, from.cost + change);
        continue;
      }
      const int32_t v = e.node;
      const Node& nv = node_[v];
      const int32_t r = nv.tree;
      // A path through v would already cost more than the bound, unless later steps lowered it, which after the
      // greedy pairing is rare: v is not scanned, and that bounds each tree's reach.
      if (node_[r].retired || nv.cost > max_path_cost_) continue;
      if (scanned >= budget) {
        result.capped = true;
        break;
      }
      if (per_tree_cap) {
        if (node_[r].tree_scans >= tree_cap) {
          result.capped = true;
          continue;
        }
        ++node_[r].tree_scans;
      }
      ++scanned;
      const Sides& sides = g_.sides[v];
      for (int k = 0; k < 3; ++k) {
        const int32_t y = sides.to[k];
        if (y == kNone || y == nv.mate) continue;
        const Node& ny = node_[y];
        const float s = sides.score[k];
        if (ny.tree == kNone) {
          const float change = s - ny.mate_score;
          if (ny.mate == kNone && nv.cost + change > max_path_cost_) continue;
          queue_.push(nv.key + change + shift, {y, v, Kind::kStep, static_cast<uint8_t>(k)});
        } else if (!ny.outer) {
          continue;  // inner: an even cycle within a tree, or another tree's (it cannot pass through us)
        } else if (ny.tree == r) {
          if (find(v) != find(y)) shrink(v, y);
        } else if (!node_[ny.tree].retired && nv.cost + ny.cost + s <= max_path_cost_) {
          queue_.push(nv.key + ny.key + s + shift, {y, v, Kind::kMeet, static_cast<uint8_t>(k)});
        }
      }
    }
    augmented_ += result.augmented;
    reset();
    return result;
  }

 private:
  // A triangle's search state and its pair, in one 32-byte record: a scan reads the records of the triangle
  // and of its three neighbours, one cache line each.
  struct Node {
    int32_t mate = kNone;
    int32_t tree = kNone;    // the root of the tree holding the triangle, or kNone
    int32_t parent = kNone;  // inner: the outer triangle it was reached from; outer in a blossom: mark_path
    int32_t base = 0;        // union–find towards the base of the triangle's blossom
    float key = 0, cost = 0;  // outer: shifted and true cost of its path from the root
    float mate_score = 0;     // 0 for an unpaired triangle
    uint8_t outer = 0;
    uint8_t retired = 0;      // a root: its tree took a path in this phase
    uint16_t tree_scans = 0;  // a root: outer triangles its tree scanned in this phase
  };
  static_assert(sizeof(Node) == 32);

  enum class Kind : uint8_t { kScan, kStep, kMeet };
  struct Entry {
    int32_t node = kNone;
    int32_t from = kNone;  // kStep, kMeet: the outer triangle scanned
    Kind kind = Kind::kScan;
    uint8_t side = 0;  // kStep, kMeet: the side of `from` crossed
  };

  void join(int32_t t, int32_t root) {
    node_[t].tree = root;
    touched_.push_back(t);
  }

  void make_outer(int32_t t, int32_t root, float key, float cost) {
    Node& d = node_[t];
    if (d.tree == kNone) join(t, root);
    d.outer = 1;
    d.key = key;
    d.cost = cost;
    queue_.push(key, {t, kNone, Kind::kScan, 0});
  }

  int32_t find(int32_t t) {
    while (node_[t].base != t) {
      node_[t].base = node_[node_[t].base].base;
      t = node_[t].base;
    }
    return t;
  }

  // The base of the blossom where the paths from outer a and b (one tree) to the root first meet.
  int32_t common_base(int32_t a, int32_t b) {
    ++stamp_value_;
    for (;;) {
      a = find(a);
      stamp_[a] = stamp_value_;
      if (node_[a].mate == kNone) break;  // the root
      a = node_[node_[a].mate].parent;
    }
    for (;;) {
      b = find(b);
      if (stamp_[b] == stamp_value_) return b;
      b = node_[node_[b].mate].parent;
    }
  }

  // Outer v and y of one tree, in different blossoms, close an odd cycle: shrink it into its base. The inner
  // triangles on it become outer at v's key (they are reached from v's side of the closing edge).
  void shrink(int32_t v, int32_t y) {
    const int32_t b = common_base(v, y);
    cycle_.clear();
    mark_path(v, b, y);
    mark_path(y, b, v);
    const Node& nv = node_[v];
    for (int32_t t : cycle_)
      if (!node_[t].outer) make_outer(t, nv.tree, nv.key, nv.cost);
    for (int32_t t : cycle_) node_[find(t)].base = b;
  }

  // Walks from outer v to base b, collecting the bases on the way and pointing each outer triangle's parent
  // across the cycle (towards `child`, the other side of the closing edge).
  void mark_path(int32_t v, int32_t b, int32_t child) {
    while (find(v) != b) {
      const int32_t m = node_[v].mate;
      cycle_.push_back(find(v));
      cycle_.push_back(find(m));
      node_[v].parent = child;
      child = m;
      v = node_[m].parent;
    }
  }

  // Turns the pairs from `last` back to its tree's root: `last` (just reached, with its parent set) was
  // unpaired or has just been freed, and ends paired with its parent.
  void augment_from(int32_t last) {
    for (int32_t v = last; v != kNone;) {
      const int32_t pv = node_[v].parent;
      const int32_t next = node_[pv].mate;
      pair(v, pv);
      v = next;
    }
  }

  // Outer x and y of two trees: first y's tree turns its path so that y is freed and its root paired (the
  // augmenting loop from y's old mate, which moves a pair along rather than adding one), then x's path takes y.
  void augment_meeting(int32_t x, int32_t y) {
    if (node_[y].mate != kNone) {
      const int32_t m = node_[y].mate;
      node_[y].mate = kNone;
      augment_from(m);
    }
    node_[y].parent = x;
    augment_from(y);
  }

  void pair(int32_t a, int32_t b) {
    node_[a].mate = b;
    node_[b].mate = a;
    node_[a].mate_score = node_[b].mate_score = static_cast<float>(g_.score(a, b));
  }

  void reset() {
    for (int32_t t : touched_) {
      Node& d = node_[t];
      d.tree = d.parent = kNone;
      d.base = t;
      d.outer = d.retired = 0;
      d.tree_scans = 0;
    }
    touched_.clear();
  }

  const CandidateGraph& g_;
  double max_path_cost_;
  std::vector<Node> node_;
  std::vector<uint32_t> stamp_;  // common_base's marks
  uint32_t stamp_value_ = 0;
  std::vector<int32_t> touched_, cycle_;
  BucketQueue<Entry> queue_;  // kept across phases, so its storage is reused
  size_t augmented_ = 0;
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
    BlossomForest forest(graph, pairing, limits.max_path_cost);
    bool stopped = false;
    auto keep_going = [&] {
      stopped = stopped || !control.keep_going(Stage::kPairing, pairing.pairs, n / 2);
      return !stopped;
    };
    // Trees may scan first_tree triangles in the first phase, ×4 each phase after: the many near leftovers
    // pair cheaply, and only the few far ones left pay for wide trees. A phase that pairs under 1% of the
    // leftovers it started from ends the search: on frontal meshes the later phases each cost a pass over the
    // mesh for a handful of paths.
    size_t cap = limits.first_tree;
    for (int phase = 0; phase < limits.max_phases && budget > 0 && leftovers.size() > 1; ++phase) {
      size_t scanned = 0;
      const auto result = forest.phase(leftovers, cap, budget, scanned, keep_going);
      budget -= std::min(budget, scanned);
      if (stopped) break;
      const size_t before = leftovers.size();
      std::erase_if(leftovers, [&](Index t) { return forest.paired(t); });
      if (result.augmented == 0 && !result.capped) break;        // a Hungarian forest: maximum cardinality
      if (100 * result.augmented < before && phase > 0 && std::isfinite(limits.max_path_cost)) break;
      if (cap < n) cap *= 4;  // no further once a tree may cover the mesh
    }
    forest.write(pairing);
    if (stopped) return pairing;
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
