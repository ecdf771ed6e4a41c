// Internal to repair: the candidate graph its searches walk, in Z order.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "quadify/mesh.hpp"
#include "quadify/pairing.hpp"

namespace quadify::repair_detail {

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

// The candidate graph in the new numbering (rank[old] = new; empty: the mesh's own). Built in parallel blocks: each
// candidate writes its own two sides, so blocks never write the same record field.
CandidateGraph candidate_graph(const TriMesh& mesh, const TriAdjacency& adjacency,
                               const std::vector<Candidate>& candidates, std::span<const Index> rank, int threads);

}  // namespace quadify::repair_detail
