#include "quadify/pairing.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <numbers>
#include <utility>

#include "parallel.hpp"
#include "quadify/pairing_strategy.hpp"

namespace quadify {
namespace {

// Whether pairing may remove the edge between triangles t and its neighbour across side k.
std::vector<uint8_t> locked_edges(const TriMesh& mesh, const TriAdjacency& adjacency) {
  std::vector<uint8_t> locked(adjacency.topology.edges.size(), 0);
  for (const auto& te : mesh.tagged_edges) {
    const int32_t e = find_edge(adjacency.topology, te.v0, te.v1);
    if (e != kNone) locked[static_cast<size_t>(e)] = 1;
  }
  return locked;
}

}  // namespace

std::array<Index, 4> quad_of(const TriMesh& mesh, Index t, int side, Index neighbour) {
  const auto& a = mesh.triangles[t];
  const Index from = a[side], to = a[(side + 1) % 3], apex = a[(side + 2) % 3];
  const auto& b = mesh.triangles[neighbour];
  Index other = b[0];
  for (Index v : b)
    if (v != from && v != to) other = v;
  return {apex, from, other, to};
}

bool score_candidates(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldView& field, double weight,
                      std::vector<Candidate>& out, const RunControl& control, int threads, double max_warp_deg) {
  const auto locked = locked_edges(mesh, adjacency);
  const bool planar = field.is_planar();
  const bool has_regions = !mesh.regions.empty();
  const double cos_max_warp = max_warp_deg >= 180 ? -2.0 : std::cos(max_warp_deg * std::numbers::pi / 180);
  const size_t n = mesh.triangles.size();
  std::vector<std::vector<Candidate>> per_block(detail::block_count(n));
  std::atomic<bool> stop{false};
  std::atomic<size_t> blocks_done{0};
  const detail::BlockControl block_control(control);
  detail::for_each_block(n, threads, [&](size_t block, size_t begin, size_t end) {
    if (stop.load(std::memory_order_relaxed)) return;
    if (!block_control.keep_going(Stage::kScoring, blocks_done.load(), per_block.size())) {
      stop = true;
      return;
    }
    std::vector<Candidate>& local = per_block[block];
    local.reserve((end - begin) * 3 / 2 + 4);
    for (size_t t = begin; t < end; ++t) {
      const size_t first = local.size();
      for (int k = 0; k < 3; ++k) {
        const int32_t nb = adjacency.neighbor[t][k];
        if (nb <= static_cast<int32_t>(t)) continue;  // boundary, or scored from the smaller triangle
        if (locked[adjacency.topology.edge_of(t, k)]) continue;
        if (has_regions && mesh.regions[t] != mesh.regions[nb]) continue;
        const auto idx = quad_of(mesh, static_cast<Index>(t), k, static_cast<Index>(nb));
        if (planar) {
          const Quad q = corners(mesh.vertices, idx);
          const double e_g = geometric_irregularity(q);
          if (e_g >= 1.0 && !is_strictly_convex(q)) continue;  // a non-convex quad is never formed
          const double e_d = weight > 0 ? directionality_error(q, field.planar().direction_at(quad_centroid(q))) : 0.0;
          local.push_back({(1 - weight) * e_g + weight * e_d, static_cast<Index>(t), static_cast<Index>(nb)});  // eq. 8
          continue;
        }
        const auto q3 = corners3(mesh.vertices, idx);
        if (warp_exceeds(q3, cos_max_warp)) continue;  // the other diagonal's split folds more than a feature edge
        const SurfaceQuad q = surface_quad(q3);
        const double e_g = geometric_irregularity(q.in_plane);
        if (e_g >= 1.0 && !is_strictly_convex(q.in_plane)) continue;
        const double e_d = weight > 0 ? directionality_error(q, field, static_cast<int32_t>(t), nb) : 0.0;
        const double score =
            std::round(((1 - weight) * e_g + weight * e_d) / kSurfaceScoreQuantum) * kSurfaceScoreQuantum;
        local.push_back({score, static_cast<Index>(t), static_cast<Index>(nb)});
      }
      // Candidates of one triangle by neighbour index, so that the order is (t0, t1) throughout.
      std::sort(local.begin() + first, local.end(), [](const Candidate& x, const Candidate& y) { return x.t1 < y.t1; });
    }
    ++blocks_done;
  });
  if (stop) return false;
  size_t total = 0;
  for (const auto& b : per_block) total += b.size();
  out.clear();
  out.reserve(total);
  for (auto& b : per_block) {
    out.insert(out.end(), b.begin(), b.end());
    b = {};
  }
  return true;
}

void sort_candidates(std::vector<Candidate>& candidates) {
  // Stable LSD radix sort on the score's order-preserving bit pattern, 16 bits a pass; passes where every
  // key has the same digit are skipped. Stability keeps the (t0, t1) order among equal scores.
  auto key = [](double score) {
    const uint64_t bits = std::bit_cast<uint64_t>(score);
    return (bits >> 63) ? ~bits : bits | (uint64_t{1} << 63);
  };
  const size_t n = candidates.size();
  std::vector<Candidate> buffer(n);
  std::vector<uint32_t> count(1u << 16);
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = 16 * pass;
    std::fill(count.begin(), count.end(), 0u);
    for (const Candidate& c : candidates) ++count[(key(c.score) >> shift) & 0xFFFF];
    if (n == 0 || count[(key(candidates[0].score) >> shift) & 0xFFFF] == n) continue;
    uint32_t sum = 0;
    for (uint32_t& c : count) sum += std::exchange(c, sum);
    for (const Candidate& c : candidates) buffer[count[(key(c.score) >> shift) & 0xFFFF]++] = c;
    candidates.swap(buffer);
  }
}

Pairing pair_greedy(size_t triangle_count, const std::vector<Candidate>& sorted) {
  Pairing pairing;
  pairing.mate.assign(triangle_count, kNone);
  for (const Candidate& c : sorted) {  // Figure 6: both triangles must still be unpaired
    if (pairing.mate[c.t0] != kNone || pairing.mate[c.t1] != kNone) continue;
    pairing.mate[c.t0] = static_cast<int32_t>(c.t1);
    pairing.mate[c.t1] = static_cast<int32_t>(c.t0);
    ++pairing.pairs;
  }
  return pairing;
}

PairingResult greedy_strategy(const PairingInput& input) {
  return {pair_greedy(input.mesh.triangles.size(), input.sorted), true, {}};  // only candidates, by construction
}

QuadMesh assemble(const TriMesh& mesh, const TriAdjacency& adjacency, const Pairing& pairing) {
  QuadMesh out;
  out.vertices = mesh.vertices;
  out.tagged_edges = mesh.tagged_edges;
  const bool has_regions = !mesh.regions.empty();
  out.quads.reserve(pairing.pairs);
  out.quad_sources.reserve(pairing.pairs);
  const size_t leftovers = mesh.triangles.size() - 2 * pairing.pairs;
  out.triangles.reserve(leftovers);
  out.triangle_sources.reserve(leftovers);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int32_t m = pairing.mate[t];
    if (m == kNone) {
      out.triangles.push_back(mesh.triangles[t]);
      out.triangle_sources.push_back(static_cast<int32_t>(t));
      if (has_regions) out.triangle_regions.push_back(mesh.regions[t]);
      continue;
    }
    if (m < static_cast<int32_t>(t)) continue;
    int side = 0;
    while (side < 3 && adjacency.neighbor[t][side] != m) ++side;
    out.quads.push_back(quad_of(mesh, static_cast<Index>(t), side, static_cast<Index>(m)));
    out.quad_sources.push_back({static_cast<int32_t>(t), m});
    if (has_regions) out.quad_regions.push_back(mesh.regions[t]);
  }
  return out;
}

}  // namespace quadify
