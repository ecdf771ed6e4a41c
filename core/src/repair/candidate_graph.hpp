// Internal to repair: the candidate graph its searches walk, and the numbering they walk it in.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "quadify/mesh.hpp"
#include "quadify/pairing.hpp"
#include "spatial_order.hpp"

namespace quadify::repair_detail {

constexpr double kNoCandidate = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------------------
// One packed record per triangle: the searches read a triangle's candidate sides from one cache line (the
// scores in float: they rank paths, they are not the output).

struct Sides {
  std::array<int32_t, 3> to;  // the neighbour across side k when that pair is a candidate, else kNone
  std::array<float, 3> score;
};

// The graph in the searches' numbering ("nodes"): node i is triangle triangle(i). Three numberings, one result:
//  - a mesh in spatial order (the pipeline's planar meshes): its own, which is the Z order;
//  - `rank` (triangle → node) given: the Z order of a mesh not in it, for searches that reach much of the mesh
//    (they step from a triangle to its neighbours: in file order nearly every step would miss the cache);
//  - `codes` given: the mesh's own numbering, for searches that reach little of a mesh not in Z order (no sort).
// The searches' only use of the numbering, the order of their roots and the ties of move_to_boundary's queue, goes
// by order_key, which is the Z order in all three: the pairs are the same.
class CandidateGraph {
 public:
  // Built in parallel blocks: each candidate writes its own two sides, so blocks never write the same record field.
  // `mate` is greedy's pairing by triangle (the searches' start), read by first_mate() only.
  CandidateGraph(const TriMesh& mesh, const TriAdjacency& adjacency, const std::vector<Candidate>& candidates,
                 std::span<const int32_t> mate, std::vector<Index> rank, const detail::TriangleCodes* codes,
                 int threads);

  std::vector<Sides> sides;       // per node
  std::vector<uint8_t> boundary;  // per node: a side on the domain boundary or on a region border
  double shift = 0;               // max − min score: makes every search step non-negative

  size_t size() const { return sides.size(); }
  Index triangle(int32_t node) const { return input_.empty() ? static_cast<Index>(node) : input_[node]; }
  // The pair the node had from greedy, as a node (kNone: unpaired).
  int32_t first_mate(int32_t node) const {
    const int32_t m = mate_[triangle(node)];
    return m == kNone || rank_.empty() ? m : static_cast<int32_t>(rank_[m]);
  }
  // Whether node order is the Z order (no codes): then nodes near in the mesh are mostly near in number too.
  bool nodes_in_z_order() const { return codes_ == nullptr; }
  // Greedy's leftovers, as nodes in Z order (the searches' roots).
  const std::vector<Index>& leftovers() const { return leftovers_; }
  // The Z order of nodes (triangle_order's: by code, ties by index), for ties between them; kNone before all.
  std::pair<uint64_t, Index> order_key(int32_t node) const {
    if (node == kNone) return {0, 0};
    if (codes_) return {(*codes_)(static_cast<Index>(node)) + 1, static_cast<Index>(node)};
    return {uint64_t{static_cast<Index>(node)} + 1, 0};
  }

  // Per node: whether it is at most `reach` candidate sides from a node on the boundary (breadth first from all of
  // them at once; what it visits is at most the nodes within `reach` of the boundary).
  std::vector<uint8_t> near_boundary(size_t reach) const;

  double score(int32_t t, int32_t neighbour) const {
    const Sides& s = sides[t];
    for (int k = 0; k < 3; ++k)
      if (s.to[k] == neighbour) return s.score[k];
    return kNoCandidate;
  }

 private:
  std::span<const int32_t> mate_;
  std::vector<Index> rank_, input_;  // triangle → node and back; empty when they are the same
  const detail::TriangleCodes* codes_;
  std::vector<Index> leftovers_;
};

}  // namespace quadify::repair_detail
