#include "quadify/smoothing.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <span>

#include "quadify/quality.hpp"

namespace quadify {
namespace {

// Compressed rows: items of row v are items[start[v] .. start[v + 1]).
struct Csr {
  std::vector<uint32_t> start;
  std::vector<Index> items;
  auto row(size_t v) const { return std::span<const Index>(items.data() + start[v], items.data() + start[v + 1]); }
};

Csr vertex_neighbours(size_t nv, const EdgeTopology& topo) {
  Csr csr;
  csr.start.assign(nv + 1, 0);
  for (const auto& e : topo.edges) {
    ++csr.start[e[0] + 1];
    ++csr.start[e[1] + 1];
  }
  std::partial_sum(csr.start.begin(), csr.start.end(), csr.start.begin());
  csr.items.resize(csr.start.back());
  std::vector<uint32_t> fill(csr.start.begin(), csr.start.end() - 1);
  for (const auto& e : topo.edges) {
    csr.items[fill[e[0]]++] = e[1];
    csr.items[fill[e[1]]++] = e[0];
  }
  return csr;
}

// Faces around each vertex; faces are the quads, then the triangles.
Csr vertex_faces(const QuadMesh& mesh) {
  Csr csr;
  const size_t nq = mesh.quads.size();
  csr.start.assign(mesh.vertices.size() + 1, 0);
  for (const auto& q : mesh.quads)
    for (Index v : q) ++csr.start[v + 1];
  for (const auto& t : mesh.triangles)
    for (Index v : t) ++csr.start[v + 1];
  std::partial_sum(csr.start.begin(), csr.start.end(), csr.start.begin());
  csr.items.resize(csr.start.back());
  std::vector<uint32_t> fill(csr.start.begin(), csr.start.end() - 1);
  for (size_t f = 0; f < nq; ++f)
    for (Index v : mesh.quads[f]) csr.items[fill[v]++] = static_cast<Index>(f);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (Index v : mesh.triangles[t]) csr.items[fill[v]++] = static_cast<Index>(nq + t);
  return csr;
}

double face_quality(const QuadMesh& mesh, size_t face) {
  const auto& V = mesh.vertices;
  if (face < mesh.quads.size()) {
    const auto& q = mesh.quads[face];
    return scaled_jacobian(corners(V, q));
  }
  const auto& t = mesh.triangles[face - mesh.quads.size()];
  return triangle_scaled_jacobian(xy(V[t[0]]), xy(V[t[1]]), xy(V[t[2]]));
}

double star_quality(const QuadMesh& mesh, const Csr& faces, size_t v) {
  double worst = std::numeric_limits<double>::infinity();
  for (Index f : faces.row(v)) worst = std::min(worst, face_quality(mesh, f));
  return worst;
}

// Boundary nodes, ends of tagged edges and nodes on region borders never move.
std::vector<uint8_t> fixed_vertices(const QuadMesh& mesh, const EdgeTopology& topo, const Csr& neighbours) {
  std::vector<uint8_t> fixed = boundary_vertices(mesh.vertices.size(), topo);
  for (const auto& te : mesh.tagged_edges) fixed[te.v0] = fixed[te.v1] = 1;
  const size_t nq = mesh.quads.size();
  const bool has_regions = !mesh.quad_regions.empty() || !mesh.triangle_regions.empty();
  if (has_regions) {
    auto region = [&](int32_t f) {
      return static_cast<size_t>(f) < nq ? mesh.quad_regions[f] : mesh.triangle_regions[f - nq];
    };
    for (size_t e = 0; e < topo.edges.size(); ++e) {
      const auto& faces = topo.edge_faces[e];
      if (faces[1] != kNone && region(faces[0]) != region(faces[1]))
        fixed[topo.edges[e][0]] = fixed[topo.edges[e][1]] = 1;
    }
  }
  for (size_t v = 0; v < fixed.size(); ++v)
    if (neighbours.row(v).empty()) fixed[v] = 1;
  return fixed;
}

}  // namespace

bool smooth(QuadMesh& mesh, int iterations, SmoothingMethod method, const RunControl& control) {
  if (iterations <= 0) return true;
  const EdgeTopology topo = build_edge_topology(mesh.vertices.size(), mesh.quads, mesh.triangles);
  const Csr neighbours = vertex_neighbours(mesh.vertices.size(), topo);
  const std::vector<uint8_t> fixed = fixed_vertices(mesh, topo, neighbours);
  const size_t nv = mesh.vertices.size();
  auto centre_of_neighbours = [&](const std::vector<Point3>& V, size_t v) {
    Point3 sum = Point3::Zero();
    for (Index u : neighbours.row(v)) sum += V[u];
    return Point3(sum / static_cast<double>(neighbours.row(v).size()));
  };

  if (method == SmoothingMethod::kLaplacian) {  // Jacobi sweeps: each node to the centre of its neighbours
    std::vector<Point3> next = mesh.vertices;
    for (int it = 0; it < iterations; ++it) {
      if (!control.keep_going(Stage::kSmoothing, static_cast<size_t>(it), static_cast<size_t>(iterations)))
        return false;
      for (size_t v = 0; v < nv; ++v) next[v] = fixed[v] ? mesh.vertices[v] : centre_of_neighbours(mesh.vertices, v);
      mesh.vertices.swap(next);
    }
    return true;
  }

  // Guarded: Gauss–Seidel moves, each kept only if the star stays valid and its worst quality does not drop.
  const Csr faces = vertex_faces(mesh);
  for (int it = 0; it < iterations; ++it) {
    if (!control.keep_going(Stage::kSmoothing, static_cast<size_t>(it), static_cast<size_t>(iterations))) return false;
    for (size_t v = 0; v < nv; ++v) {
      if (fixed[v]) continue;
      const Point3 old = mesh.vertices[v];
      const double before = star_quality(mesh, faces, v);
      const Point3 target = centre_of_neighbours(mesh.vertices, v);
      bool accepted = false;
      for (double step : {1.0, 0.5, 0.25}) {
        mesh.vertices[v] = old + step * (target - old);
        const double after = star_quality(mesh, faces, v);
        if (after > 0 && after >= before) {
          accepted = true;
          break;
        }
      }
      if (!accepted) mesh.vertices[v] = old;
    }
  }
  return true;
}

}  // namespace quadify
