#include "candidate_graph.hpp"

#include <algorithm>
#include <utility>

#include "parallel.hpp"
#include "prefetch.hpp"

namespace quadify::repair_detail {

CandidateGraph candidate_graph(const TriMesh& mesh, const TriAdjacency& adjacency,
                               const std::vector<Candidate>& candidates, std::span<const Index> rank_of, int threads) {
  const size_t n = adjacency.neighbor.size();
  const auto rank = [&](Index t) { return rank_of.empty() ? t : rank_of[t]; };
  CandidateGraph g;
  g.sides.assign(n, Sides{{kNone, kNone, kNone}, {0, 0, 0}});
  g.boundary.assign(n, 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> range(detail::block_count(candidates.size()), {kInf, -kInf});
  detail::for_each_block(candidates.size(), threads, [&](size_t b, size_t begin, size_t end) {
    auto& [lo, hi] = range[b];
    for (size_t i = begin; i < end; ++i) {
      if (i + detail::kPrefetchAhead < end) {  // candidates in score order reach their triangles out of order
        const Candidate& ahead = candidates[i + detail::kPrefetchAhead];
        for (const Index t : {ahead.t0, ahead.t1}) {
          detail::prefetch(&adjacency.neighbor[t]);
          detail::prefetch(&g.sides[rank(t)]);
        }
      }
      const Candidate& c = candidates[i];
      for (const auto& [t, other] : {std::pair{c.t0, c.t1}, std::pair{c.t1, c.t0}}) {
        for (int k = 0; k < 3; ++k) {
          if (adjacency.neighbor[t][k] != static_cast<int32_t>(other)) continue;
          g.sides[rank(t)].to[k] = static_cast<int32_t>(rank(other));
          g.sides[rank(t)].score[k] = static_cast<float>(c.score);
        }
      }
      lo = std::min(lo, c.score);
      hi = std::max(hi, c.score);
    }
  });
  if (!candidates.empty()) {
    double lo = kInf, hi = -kInf;
    for (const auto& [block_lo, block_hi] : range) {
      lo = std::min(lo, block_lo);
      hi = std::max(hi, block_hi);
    }
    g.shift = hi - lo;
  }
  const bool has_regions = !mesh.regions.empty();
  detail::for_each_block(n, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      for (int32_t nb : adjacency.neighbor[t]) {
        if (nb == kNone || (has_regions && mesh.regions[t] != mesh.regions[nb])) g.boundary[rank(t)] = 1;
      }
    }
  });
  return g;
}

}  // namespace quadify::repair_detail
