#include "candidate_graph.hpp"

#include <algorithm>
#include <utility>

#include "parallel.hpp"
#include "prefetch.hpp"

namespace quadify::repair_detail {

CandidateGraph::CandidateGraph(const TriMesh& mesh, const TriAdjacency& adjacency,
                               const std::vector<Candidate>& candidates, std::span<const int32_t> mate,
                               std::vector<Index> rank, const detail::TriangleCodes* codes, int threads)
    : mate_(mate), rank_(std::move(rank)), codes_(codes) {
  const size_t n = adjacency.neighbor.size();
  const auto node = [&](Index t) { return rank_.empty() ? t : rank_[t]; };
  if (!rank_.empty()) {
    input_.resize(n);
    detail::for_each_block(n, threads, [&](size_t, size_t begin, size_t end) {
      for (size_t t = begin; t < end; ++t) input_[rank_[t]] = static_cast<Index>(t);
    });
  }
  sides.assign(n, Sides{{kNone, kNone, kNone}, {0, 0, 0}});
  boundary.assign(n, 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> range(detail::block_count(candidates.size()), {kInf, -kInf});
  detail::for_each_block(candidates.size(), threads, [&](size_t b, size_t begin, size_t end) {
    auto& [lo, hi] = range[b];
    for (size_t i = begin; i < end; ++i) {
      if (i + detail::kPrefetchAhead < end) {  // candidates in score order reach their triangles out of order
        const Candidate& ahead = candidates[i + detail::kPrefetchAhead];
        for (const Index t : {ahead.t0, ahead.t1}) {
          detail::prefetch(&adjacency.neighbor[t]);
          detail::prefetch(&sides[node(t)]);
        }
      }
      const Candidate& c = candidates[i];
      for (const auto& [t, other] : {std::pair{c.t0, c.t1}, std::pair{c.t1, c.t0}}) {
        for (int k = 0; k < 3; ++k) {
          if (adjacency.neighbor[t][k] != static_cast<int32_t>(other)) continue;
          sides[node(t)].to[k] = static_cast<int32_t>(node(other));
          sides[node(t)].score[k] = static_cast<float>(c.score);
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
    shift = hi - lo;
  }
  const bool has_regions = !mesh.regions.empty();
  detail::for_each_block(n, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      for (int32_t nb : adjacency.neighbor[t]) {
        if (nb == kNone || (has_regions && mesh.regions[t] != mesh.regions[nb])) boundary[node(t)] = 1;
      }
    }
  });
  // The roots: in node order when that is the Z order, else sorted into it (by code, ties by index, as
  // triangle_order sorts; they are few when there are codes).
  for (size_t i = 0; i < n; ++i)
    if (mate_[triangle(static_cast<int32_t>(i))] == kNone) leftovers_.push_back(static_cast<Index>(i));
  if (codes_) {
    std::vector<std::pair<uint64_t, Index>> keyed(leftovers_.size());
    for (size_t i = 0; i < keyed.size(); ++i) keyed[i] = {(*codes_)(leftovers_[i]), leftovers_[i]};
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 0; i < keyed.size(); ++i) leftovers_[i] = keyed[i].second;
  }
}

std::vector<uint8_t> CandidateGraph::near_boundary(size_t reach) const {
  std::vector<uint8_t> near(boundary);
  std::vector<int32_t> level, next;
  for (size_t i = 0; i < near.size(); ++i)
    if (near[i]) level.push_back(static_cast<int32_t>(i));
  for (size_t step = 0; step < reach && !level.empty(); ++step) {
    next.clear();
    for (const int32_t t : level) {
      for (const int32_t y : sides[t].to) {
        if (y == kNone || near[y]) continue;
        near[y] = 1;
        next.push_back(y);
      }
    }
    level.swap(next);
  }
  return near;
}

}  // namespace quadify::repair_detail
