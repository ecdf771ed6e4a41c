#include "quadify/split.hpp"

#include <algorithm>
#include <limits>

#include "parallel.hpp"

#include "quadify/surface_projection.hpp"

namespace quadify {
namespace {

// The point of the source triangles (those given) nearest to p; p itself if none is given.
Point3 nearest_on_sources(const TriMesh& surface, const Point3& p, const std::array<int32_t, 2>& sources) {
  Point3 best = p;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int32_t s : sources) {
    if (s == kNone) continue;
    const auto& t = surface.triangles[s];
    const Point3 q =
        closest_point_on_triangle(p, surface.vertices[t[0]], surface.vertices[t[1]], surface.vertices[t[2]]);
    if ((q - p).squaredNorm() < best_d2) {
      best_d2 = (q - p).squaredNorm();
      best = q;
    }
  }
  return best;
}

}  // namespace

QuadMesh split_to_all_quads(const QuadMesh& mesh, const TriMesh* surface, int threads) {  // Figure 2
  const EdgeTopology topo = build_edge_topology(mesh.vertices.size(), mesh.quads, mesh.triangles, threads);
  const size_t nv = mesh.vertices.size(), ne = topo.edges.size(), nq = mesh.quads.size();
  const size_t nt = mesh.triangles.size();

  // Vertices: the input's, then one per edge (its midpoint), then one per face (its centre). Quads: four per quad,
  // then three per triangle, each face's at a place known in advance, so that faces split in parallel.
  QuadMesh out;
  out.vertices.resize(nv + ne + nq + nt);
  std::copy(mesh.vertices.begin(), mesh.vertices.end(), out.vertices.begin());
  detail::for_each_block(ne, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t e = begin; e < end; ++e)
      out.vertices[nv + e] = (mesh.vertices[topo.edges[e][0]] + mesh.vertices[topo.edges[e][1]]) / 2;
  });
  const auto midpoint = [&](size_t face, int side) { return static_cast<Index>(nv + topo.edge_of(face, side)); };

  const size_t quads = 4 * nq + 3 * nt;
  out.quads.resize(quads);
  out.quad_sources.resize(quads);
  const bool has_regions = !mesh.quad_regions.empty() || !mesh.triangle_regions.empty();
  if (has_regions) out.quad_regions.resize(quads);

  // Corner k of an n-gon becomes the quad (corner k, midpoint of side k, centre, midpoint of side k − 1).
  auto split_face = [&](size_t face, const Index* corners, int n, std::array<int32_t, 2> source, int32_t region) {
    Point3 centre = Point3::Zero();
    for (int k = 0; k < n; ++k) centre += mesh.vertices[corners[k]];
    centre /= n;
    if (surface && n == 4) centre = nearest_on_sources(*surface, centre, source);
    const auto c = static_cast<Index>(nv + ne + face);
    out.vertices[c] = centre;
    const size_t first = face < nq ? 4 * face : 4 * nq + 3 * (face - nq);
    for (int k = 0; k < n; ++k) {
      out.quads[first + k] = {corners[k], midpoint(face, k), c, midpoint(face, (k + n - 1) % n)};
      out.quad_sources[first + k] = source;
      if (has_regions) out.quad_regions[first + k] = region;
    }
  };
  detail::for_each_block(nq + nt, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      if (f < nq) {
        split_face(f, mesh.quads[f].data(), 4,
                   mesh.quad_sources.empty() ? std::array<int32_t, 2>{kNone, kNone} : mesh.quad_sources[f],
                   mesh.quad_regions.empty() ? 0 : mesh.quad_regions[f]);
      } else {
        const size_t t = f - nq;
        const int32_t source = mesh.triangle_sources.empty() ? kNone : mesh.triangle_sources[t];
        split_face(f, mesh.triangles[t].data(), 3, {source, kNone},
                   mesh.triangle_regions.empty() ? 0 : mesh.triangle_regions[t]);
      }
    }
  });

  for (const auto& te : mesh.tagged_edges) {
    const int32_t e = find_edge(topo, te.v0, te.v1);
    if (e == kNone) continue;
    const auto m = static_cast<Index>(nv + e);
    out.tagged_edges.push_back({te.v0, m, te.tag});
    out.tagged_edges.push_back({m, te.v1, te.tag});
  }
  return out;
}

}  // namespace quadify
