#include "quadify/pairing.hpp"

#include <algorithm>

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

bool score_candidates(const TriMesh& mesh, const TriAdjacency& adjacency, const DirectionField& field, double weight,
                      std::vector<Candidate>& out, const RunControl& control) {
  const auto locked = locked_edges(mesh, adjacency);
  const bool has_regions = !mesh.regions.empty();
  out.clear();
  out.reserve(mesh.triangles.size() * 3 / 2);
  const size_t n = mesh.triangles.size();
  for (size_t t = 0; t < n; ++t) {
    if (t % RunControl::kPollInterval == 0 && !control.keep_going(Stage::kScoring, t, n)) return false;
    for (int k = 0; k < 3; ++k) {
      const int32_t nb = adjacency.neighbor[t][k];
      if (nb <= static_cast<int32_t>(t)) continue;  // boundary, or scored from the smaller triangle
      if (locked[adjacency.topology.edge_of(t, k)]) continue;
      if (has_regions && mesh.regions[t] != mesh.regions[nb]) continue;
      const auto idx = quad_of(mesh, static_cast<Index>(t), k, static_cast<Index>(nb));
      const Quad q{mesh.vertices[idx[0]], mesh.vertices[idx[1]], mesh.vertices[idx[2]], mesh.vertices[idx[3]]};
      if (!is_strictly_convex(q)) continue;  // a non-convex quad is never formed
      const double e_g = geometric_irregularity(q);
      const double e_d = weight > 0 ? directionality_error(q, field.direction_at(quad_centroid(q))) : 0.0;
      out.push_back({(1 - weight) * e_g + weight * e_d, static_cast<Index>(t), static_cast<Index>(nb)});  // eq. 8
    }
  }
  return true;
}

void sort_candidates(std::vector<Candidate>& candidates) {
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    if (x.score != y.score) return x.score < y.score;
    return x.t0 != y.t0 ? x.t0 < y.t0 : x.t1 < y.t1;
  });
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
