#include "quadify/metrics.hpp"

#include <algorithm>
#include <cstdlib>

#include "quadify/quality.hpp"

namespace quadify {
Metrics compute_metrics(const QuadMesh& mesh, const DirectionField& field) {
  Metrics m;
  m.quads = mesh.quads.size();
  m.triangles = mesh.triangles.size();
  m.vertices = mesh.vertices.size();
  const auto& V = mesh.vertices;

  double sum_g = 0, sum_d = 0;  // eqs. 10 and 11
  m.min_scaled_jacobian = mesh.quads.empty() ? 1.0 : 2.0;
  for (const auto& idx : mesh.quads) {
    const Quad q{V[idx[0]], V[idx[1]], V[idx[2]], V[idx[3]]};
    const double e_g = geometric_irregularity(q);
    sum_g += e_g;
    m.max_e_g = std::max(m.max_e_g, e_g);
    sum_d += directionality_error(q, field.direction_at(quad_centroid(q)));
    const double sj = scaled_jacobian(q);
    m.min_scaled_jacobian = std::min(m.min_scaled_jacobian, sj);
    m.inverted_elements += sj <= 0 ? 1 : 0;
  }
  for (const auto& t : mesh.triangles) m.inverted_elements += triangle_scaled_jacobian(V[t[0]], V[t[1]], V[t[2]]) <= 0;
  if (m.quads > 0) {
    m.mean_e_g = sum_g / static_cast<double>(m.quads);
    m.mean_e_d = sum_d / static_cast<double>(m.quads);
  }

  // Eq. 12: dv is the number of nodes sharing an element edge with the node.
  const EdgeTopology topo = build_edge_topology(V.size(), mesh.quads, mesh.triangles);
  std::vector<uint32_t> degree(V.size(), 0);
  for (const auto& e : topo.edges) {
    ++degree[e[0]];
    ++degree[e[1]];
  }
  const auto on_boundary = boundary_vertices(V.size(), topo);
  double sum_all = 0, sum_interior = 0;
  size_t nodes = 0, interior = 0;
  for (size_t v = 0; v < V.size(); ++v) {
    if (degree[v] == 0) continue;  // not part of any element
    const int dv = static_cast<int>(degree[v]);
    const int D = on_boundary[v] ? 2 : 4;
    sum_all += std::abs(dv - D);
    ++nodes;
    if (!on_boundary[v]) {
      sum_interior += std::abs(dv - 4);
      ++interior;
    }
  }
  m.e_t = nodes ? sum_all / static_cast<double>(nodes) : 0.0;
  m.e_t_interior = interior ? sum_interior / static_cast<double>(interior) : 0.0;
  return m;
}

}  // namespace quadify
