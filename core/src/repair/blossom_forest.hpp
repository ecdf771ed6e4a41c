// Internal to repair: alternating paths, their cost, and the forest of searches that finds them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "bucket_queue.hpp"
#include "candidate_graph.hpp"
#include "parallel.hpp"
#include "prefetch.hpp"
#include "quadify/pairing.hpp"
#include "quadify/repair.hpp"

namespace quadify::repair_detail {

// Alternating paths and their cost.
//
// "Outer" triangles are those an alternating path from a leftover u reaches at an even step: u itself, and
// the old mate y' of every triangle y the path enters across a non-pair candidate side. Stepping from outer x
// across candidate x–y to y' = mate(y) replaces the pair y–y' by x–y and changes the total score by
// score(x, y) − score(y, y'), which may be negative. Dijkstra needs non-negative steps, so each step costs that
// change plus `shift` = max − min score (≥ 0): a path of k steps is ranked by its true cost + k·shift. We chose
// this over a label-correcting search on the true cost because it keeps a plain Dijkstra with a hard bound on
// the triangles it takes, and the length penalty it adds prefers short paths, which disturb fewer quads (an
// augmenting path always adds one pair, so ranking by length too does not trade away pairs).

// Augmenting paths from all leftovers at once, through blossoms.
//
// Edmonds' maximum-matching search in its forest form: one alternating tree per leftover (its root), grown
// together in order of shifted cost (above; an inner triangle joins the tree across the cheapest step that
// reaches it: the step is queued and taken when it comes out, if no other tree has the triangle by then), a
// chunk of roots at a time (see kChunk). Scanning outer x finds, across each candidate side x–y:
//  - y in no tree: a step to y, whose mate becomes outer; or, when y is unpaired, an augmenting path;
//  - y outer in the same tree, in another blossom: an odd cycle, shrunk into its base (the base of each
//    triangle is kept in a union–find, so a shrink costs the cycle's length, not a pass over the tree); its
//    inner triangles become outer and are scanned, and its outer ones get a parent across the closing side, so
//    that a path can leave the blossom at its base going either way round (Edmonds 1965);
//  - y outer in another live tree: a meeting, an augmenting path, taken at once (see grow()).
// Taking a path turns the pairs along it and retires both trees; other trees are untouched, as every triangle
// belongs to one tree. A retired tree's triangles are then free for the live trees to grow into, with their new
// pairs (in Hopcroft–Karp they stay blocked until the next phase; here trees that met one go on growing, which
// pairs in the first phase most of what a second one found).
//
// A path is taken only if it raises the total score by at most `max_path_cost` (repair() may lift the bound
// for a second round). On structured (frontal) meshes the last leftovers are far apart and the paths joining
// them turn dozens of well-aligned quads: pairing every one of them raised mean e_d by half on a 100k plate
// while pairing 0.3% more triangles.

class BlossomForest {
 public:
  // Every node as greedy left it (the records are written in parallel blocks, each its own).
  BlossomForest(const CandidateGraph& graph, double max_path_cost, int threads)
      : g_(graph), max_path_cost_(max_path_cost), node_(graph.size()) {
    detail::for_each_block(node_.size(), threads, [&](size_t, size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const auto t = static_cast<int32_t>(i);
        Node& d = node_[t];
        d.mate = g_.first_mate(t);
        d.base = t;
        if (d.mate != kNone) d.mate_score = static_cast<float>(g_.score(t, d.mate));
      }
    });
  }

  bool paired(Index t) const { return node_[t].mate != kNone; }
  void set_max_path_cost(double cost) { max_path_cost_ = cost; }

  // Writes the pairing reached into `out` (greedy's, by triangle, which the graph was built from).
  void write(Pairing& out, int threads) const {
    detail::for_each_block(node_.size(), threads, [&](size_t, size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const int32_t m = node_[i].mate;
        out.mate[g_.triangle(static_cast<int32_t>(i))] = m == kNone ? kNone : static_cast<int32_t>(g_.triangle(m));
      }
    });
    out.pairs += augmented_;
  }

  // Moves leftover u to a triangle on the boundary of its region, where a lone triangle disturbs the quad mesh
  // least: along the even alternating path of least shifted cost (the nearest, cheapest first) whose triangles
  // are all different, taking at most `limit` triangles from the queue (counted into `settled`). Blossoms are not
  // shrunk here: a path that holds both triangles of a pair is passed over. The move is made whatever its
  // score change up to `max_cost` (the path's sum of score changes): a leftover inside the mesh costs more in
  // quality than the score says (it makes irregular vertices inside), but a dear move turns many good pairs.
  // Returns whether it moved.
  bool move_to_boundary(int32_t u, size_t limit, double max_cost, size_t& settled) {
    const float shift = static_cast<float>(g_.shift);
    int32_t found = kNone;
    push_move({0, u, kNone});
    while (!heap_.empty() && settled < limit) {
      std::pop_heap(heap_.begin(), heap_.end(), MoveAfter{g_});
      const MoveEntry e = heap_.back();
      heap_.pop_back();
      Node& d = node_[e.node];
      if (d.outer) continue;
      d.outer = 1;
      d.parent = e.from;
      ++settled;
      if (e.node != u && g_.boundary[e.node] && simple_path(e.node)) {
        if (path_cost(e.node, e.key) <= max_cost) found = e.node;
        break;
      }
      const Sides& sides = g_.sides[e.node];
      for (int k = 0; k < 3; ++k) {
        const int32_t y = sides.to[k];
        if (y == kNone || y == d.mate || y == u) continue;
        const int32_t ym = node_[y].mate;
        if (ym == kNone || ym == e.node || node_[ym].outer) continue;
        const float key = e.key + sides.score[k] - node_[y].mate_score + shift;
        if (node_[ym].tree == kNone || key < node_[ym].key) push_move({key, ym, e.node});
      }
    }
    if (found != kNone) {  // every pair on the way turns, and `found` is left over instead of u
      int32_t cur = found, m = node_[cur].mate;
      node_[cur].mate = kNone;
      node_[cur].mate_score = 0;
      for (; node_[cur].parent != kNone; cur = node_[cur].parent) {
        const int32_t next = node_[node_[cur].parent].mate;
        pair(node_[cur].parent, m);
        m = next;
      }
    }
    for (int32_t t : touched_) {
      Node& d = node_[t];
      d.tree = d.parent = kNone;
      d.outer = 0;
    }
    touched_.clear();
    heap_.clear();
    return found != kNone;
  }

  struct PhaseResult {
    size_t augmented = 0;
    bool capped = false;  // a tree reached tree_cap, or the phase ran out of budget
    bool stopped = false;
    bool poor_yield = false;  // ended by its YieldFloor
  };

  // When a phase may end for a poor yield: once it has scanned at least `sample` triangles (counted at the end of a
  // chunk of roots), if it found fewer than one path per `scans_per_path` of them and at most `max_left` of its roots
  // are still unpaired. scans_per_path 0: never.
  struct YieldFloor {
    size_t sample = 0, scans_per_path = 0, max_left = 0;
  };

  // One phase from the unpaired triangles among `roots`; each tree scans at most `tree_cap` outer triangles, the
  // phase at most `budget` (counted into `scanned`), and it ends after `max_paths` paths, or by `floor`. False from
  // `keep_going` stops it.
  template <typename KeepGoing>
  PhaseResult phase(const std::vector<Index>& roots, size_t tree_cap, size_t budget, size_t max_paths, size_t& scanned,
                    const YieldFloor& floor, KeepGoing&& keep_going) {
    PhaseResult result;
    size_t pops = 0;
    stream_ = stream_end_ = 0;
    for (size_t first = 0; first < roots.size() && !result.stopped && result.augmented < max_paths && scanned < budget;
         first += kChunk) {
      stream_next_chunk(roots, first + kChunk);
      seed(roots, first);
      grow(tree_cap, budget, max_paths, scanned, pops, result, keep_going);
      reset();
      if (floor.scans_per_path > 0 && scanned >= floor.sample && result.augmented * floor.scans_per_path < scanned &&
          roots.size() - 2 * result.augmented <= floor.max_left) {
        result.poor_yield = true;
        break;
      }
    }
    augmented_ += result.augmented;
    return result;
  }

 private:
  // The trees are grown kChunk roots at a time, in the Z order of the roots: one chunk's trees stay within a
  // small part of the mesh whose records stay in cache, where growing all trees at once sweeps the whole mesh
  // with every bucket of the queue (on 1M-triangle gmsh meshes: the same scans in 0.3 s instead of 0.5 s, and
  // the same pairing to within 10% of its leftovers). A chunk's trees meet each other and reach the unpaired
  // triangles of later chunks directly; the triangles of earlier chunks' trees are free again.
  static constexpr size_t kChunk = 256;

  void seed(const std::vector<Index>& roots, size_t first) {
    queue_.reset(g_.shift / 8);
    retired_.clear();
    tree_scans_.clear();
    for (size_t i = first; i < std::min(roots.size(), first + kChunk); ++i) {
      const Index u = roots[i];
      if (node_[u].mate != kNone) continue;
      const auto id = static_cast<int32_t>(retired_.size());
      retired_.push_back(0);
      tree_scans_.push_back(0);
      join(static_cast<int32_t>(u), id);
      make_outer(static_cast<int32_t>(u), 0, 0);
    }
  }

  template <typename KeepGoing>
  void grow(size_t tree_cap, size_t budget, size_t max_paths, size_t& scanned, size_t& pops, PhaseResult& result,
            KeepGoing&& keep_going) {
    const float shift = static_cast<float>(g_.shift);
    Entry e;
    while (result.augmented < max_paths && queue_.pop(e)) {
      prefetch_ahead();
      stream();
      if (++pops % RunControl::kPollInterval == 0 && !keep_going()) {
        result.stopped = true;
        break;
      }
      if (e.kind == Kind::kMeet) {  // outer e.from of one tree, outer e.node of another (checked again: trees
                                    // may have taken a path and their triangles joined others since)
        const Node &x = node_[e.from], &y = node_[e.node];
        if (!live(x) || !live(y) || !x.outer || !y.outer || x.tree == y.tree) continue;
        retired_[x.tree] = retired_[y.tree] = 1;
        augment_meeting(e.from, e.node);
        ++result.augmented;
        continue;
      }
      if (e.kind == Kind::kStep) {  // inner e.node reached from outer e.from, unless a tree has it now
        const Node& from = node_[e.from];
        Node& to = node_[e.node];
        if (!live(from) || !from.outer || live(to)) continue;
        const int32_t r = from.tree;
        join(e.node, r);
        to.parent = e.from;
        if (to.mate == kNone) {  // an unpaired triangle outside every tree (not a root): a path
          retired_[r] = 1;
          augment_from(e.node);
          ++result.augmented;
          continue;
        }
        const float change = g_.sides[e.from].score[e.side] - to.mate_score;
        join(to.mate, r);
        make_outer(to.mate, from.key + change + shift, from.cost + change);
        continue;
      }
      const int32_t v = e.node;
      const Node& nv = node_[v];
      const int32_t r = nv.tree;
      // A path through v would already cost more than the bound, unless later steps lowered it, which after the
      // greedy pairing is rare: v is not scanned, and that bounds each tree's reach.
      if (!live(nv) || !nv.outer || nv.cost > max_path_cost_) continue;
      if (scanned >= budget) {
        result.capped = true;
        break;
      }
      if (tree_scans_[r] >= tree_cap) {
        result.capped = true;
        continue;
      }
      ++tree_scans_[r];
      ++scanned;
      const Sides& sides = g_.sides[v];
      for (int k = 0; k < 3; ++k) {
        const int32_t y = sides.to[k];
        if (y == kNone || y == nv.mate) continue;
        const Node& ny = node_[y];
        const float s = sides.score[k];
        if (!live(ny)) {
          const float change = s - ny.mate_score;
          if (ny.mate == kNone && nv.cost + change > max_path_cost_) continue;
          queue_.push(nv.key + change + shift, {y, v, Kind::kStep, static_cast<uint8_t>(k)});
        } else if (!ny.outer) {
          continue;  // inner: an even cycle within a tree, or another tree's (it cannot pass through us)
        } else if (ny.tree == r) {
          if (find(v) != find(y)) shrink(v, y);
        } else if (nv.cost + ny.cost + s <= max_path_cost_) {
          // Taken as soon as it comes out of the current bucket. Queued at the whole path's key (both depths
          // + s + shift) instead, meetings came out only after every tree had grown to twice the depth: the
          // phase scanned 1.5× as many triangles, for quads no better (mean e_g and e_d within 1% on gmsh's).
          queue_.push(nv.key, {y, v, Kind::kMeet, static_cast<uint8_t>(k)});
        }
      }
    }
  }

  // The queue's next entries are scanned soon (most are scans), and a scan reads its triangle's sides, then the records
  // of the neighbours they name: the sides of the entry two on, and the neighbours of the one after (whose sides
  // came one pop earlier), are asked for now. Most pops miss the cache otherwise (perf on 1M gmsh meshes: the
  // loads of a scanned triangle's sides and of its neighbours' records took a third of the search).
  void prefetch_ahead() const {
    if (const Entry* far = queue_.peek(kAhead)) detail::prefetch(&g_.sides[far->node]);
    if (const Entry* near = queue_.peek(kAhead / 2)) {
      const Sides& sides = g_.sides[near->node];
      detail::prefetch(&node_[near->node]);
      for (const int32_t y : sides.to)
        if (y != kNone) detail::prefetch(&node_[y]);
    }
  }
  static constexpr size_t kAhead = 8;

  // Where the nodes are numbered in Z order, a chunk's trees read the records (and sides) of a run of nodes about as
  // long as the span of its roots, in no order the prefetchers of the machine can follow: while one chunk grows, the
  // next chunk's run is read ahead, one line of records a pop, in order (about a quarter less time in the first phase
  // on 1M gmsh meshes).
  void stream_next_chunk(const std::vector<Index>& roots, size_t first) {
    if (!g_.nodes_in_z_order() || first >= roots.size()) return;
    const size_t last = std::min(roots.size(), first + kChunk) - 1;
    const size_t lo = roots[first] > kStreamMargin ? roots[first] - kStreamMargin : 0;
    stream_ = std::max(stream_, lo);
    stream_end_ = std::min(node_.size(), size_t{roots[last]} + kStreamMargin);
  }
  void stream() {
    for (int i = 0; i < kStreamRate && stream_ < stream_end_; ++i, stream_ += 2) {
      detail::prefetch(node_.data() + stream_);  // two records a line, their sides one or two lines
      detail::prefetch(g_.sides.data() + stream_);
      detail::prefetch(g_.sides.data() + stream_ + 1);
    }
  }
  static constexpr size_t kStreamMargin = 256;
  static constexpr int kStreamRate = 1;

  // A triangle's search state and its pair, in one 32-byte record: a scan reads the records of the triangle
  // and of its three neighbours, one cache line each. The state of a triangle whose tree is retired is stale
  // and cleared when it joins another (join).
  struct Node {
    int32_t mate = kNone;
    int32_t parent = kNone;   // inner: the outer triangle it was reached from; outer in a blossom: mark_path
    int32_t base = 0;         // union–find towards the base of the triangle's blossom
    float key = 0, cost = 0;  // outer: shifted and true cost of its path from the root
    float mate_score = 0;     // 0 for an unpaired triangle
    int32_t tree = kNone;     // the tree holding the triangle (an index into retired_), or kNone
    uint8_t outer = 0;        // move_to_boundary: settled
    uint8_t mark = 0;         // common_base's and simple_path's scratch, 0 between calls
  };
  static_assert(sizeof(Node) == 32);

  enum class Kind : uint8_t { kScan, kStep, kMeet };
  struct Entry {
    int32_t node = kNone;
    int32_t from = kNone;  // kStep, kMeet: the outer triangle scanned
    Kind kind = Kind::kScan;
    uint8_t side = 0;  // kStep, kMeet: the side of `from` crossed
  };

  struct MoveEntry {
    float key;  // shifted cost
    int32_t node;
    int32_t from;
  };
  // The heap's order, least first: by key, ties in the Z order of node, then of from. The Z order is asked for only on
  // a tie (rare: the keys are sums of scores), so an entry is 12 bytes, not the 48 that would hold it.
  struct MoveAfter {
    const CandidateGraph& g;
    bool operator()(const MoveEntry& a, const MoveEntry& b) const {
      if (a.key != b.key) return a.key > b.key;
      if (a.node != b.node) return g.order_key(a.node) > g.order_key(b.node);
      return g.order_key(a.from) > g.order_key(b.from);
    }
  };

  // The score change of move_to_boundary's path to `end`, settled with shifted key `key`: each step's key adds
  // g_.shift to its score change.
  double path_cost(int32_t end, float key) const {
    size_t steps = 0;
    for (int32_t cur = end; node_[cur].parent != kNone; cur = node_[cur].parent) ++steps;
    return static_cast<double>(key) - static_cast<double>(steps) * static_cast<double>(static_cast<float>(g_.shift));
  }

  // move_to_boundary's queue; Node::tree = 0 marks a triangle it has touched, Node::key its best key so far.
  void push_move(const MoveEntry& e) {
    Node& d = node_[e.node];
    if (d.tree == kNone) {
      d.tree = 0;
      touched_.push_back(e.node);
    }
    d.key = e.key;
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), MoveAfter{g_});
  }

  // Whether the path back from settled `last` visits each triangle once: it does not when it holds both
  // triangles of a pair as outer (an odd cycle, which move_to_boundary does not shrink).
  bool simple_path(int32_t last) {
    bool simple = true;
    marked_.clear();
    for (int32_t o = last; o != kNone; o = node_[o].parent) {
      for (int32_t t : {o, node_[o].mate}) {
        if (t == kNone) continue;
        if (node_[t].mark) simple = false;
        node_[t].mark = 1;
        marked_.push_back(t);
      }
    }
    for (int32_t t : marked_) node_[t].mark = 0;
    return simple;
  }

  // In a tree that has not taken a path in this phase. A retired tree's triangles are free to join others.
  bool live(const Node& d) const { return d.tree != kNone && !retired_[d.tree]; }

  // Into tree `id`, as inner, clearing what an earlier (retired) tree left.
  void join(int32_t t, int32_t id) {
    Node& d = node_[t];
    if (d.tree == kNone) touched_.push_back(t);
    d.tree = id;
    d.parent = kNone;
    d.base = t;
    d.outer = 0;
  }

  void make_outer(int32_t t, float key, float cost) {
    Node& d = node_[t];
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
    marked_.clear();
    for (;;) {
      a = find(a);
      node_[a].mark = 1;
      marked_.push_back(a);
      if (node_[a].mate == kNone) break;  // the root
      a = node_[node_[a].mate].parent;
    }
    for (;;) {
      b = find(b);
      if (node_[b].mark) break;
      b = node_[node_[b].mate].parent;
    }
    for (int32_t t : marked_) node_[t].mark = 0;
    return b;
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
      if (!node_[t].outer) make_outer(t, nv.key, nv.cost);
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
      d.outer = 0;
    }
    touched_.clear();
  }

  const CandidateGraph& g_;
  double max_path_cost_;
  std::vector<Node> node_;
  std::vector<uint8_t> retired_;      // per tree of this phase: it took a path
  std::vector<uint32_t> tree_scans_;  // per tree of this phase: outer triangles it scanned
  std::vector<int32_t> touched_, cycle_, marked_;
  std::vector<MoveEntry> heap_;  // move_to_boundary's binary heap, kept from one move to the next
  BucketQueue<Entry> queue_;     // kept across phases, so its storage is reused
  size_t augmented_ = 0;
  size_t stream_ = 0, stream_end_ = 0;  // the records still to read ahead
};

}  // namespace quadify::repair_detail
