#include "quadify/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

#include <Eigen/Geometry>

#include "parallel.hpp"
#include "quad_descent.hpp"
#include "quadify/quality.hpp"
#include "vertex_rows.hpp"

namespace quadify {
namespace {

using Csr = detail::VertexRows;

// descend_on_smoothed_quads: every movable vertex with a quad of e_g above 0.01, the score 0.8·e_g + 0.2·e_d, ten
// sweeps, at most 500,000 searches (about 1 s at 1M triangles on two cores: 12 s unbounded); a star's worst e_g may
// rise to 0.3 (remesh's "far from square"), its least scaled Jacobian stays at least min(as it was, the guard's floor).
constexpr detail::DescentSettings kSmoothedDescent{.shape_above = 0.01,
                                                   .field_weight = 0.2,
                                                   .sweeps = 10,
                                                   .shape_ceiling = 0.3,
                                                   .quality_floor = kGuardedQualityFloor,
                                                   .max_searches = 500'000};

Csr vertex_neighbours(size_t nv, const EdgeTopology& topo) {
  return detail::vertex_rows(nv, [&](auto&& emit) {
    for (const auto& e : topo.edges) {
      emit(e[0], e[1]);
      emit(e[1], e[0]);
    }
  });
}

// Faces around each vertex; faces are the quads, then the triangles.
Csr vertex_faces(const QuadMesh& mesh) {
  const size_t nq = mesh.quads.size();
  return detail::vertex_rows(mesh.vertices.size(), [&](auto&& emit) {
    for (size_t f = 0; f < nq; ++f)
      for (Index v : mesh.quads[f]) emit(v, static_cast<uint32_t>(f));
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      for (Index v : mesh.triangles[t]) emit(v, static_cast<uint32_t>(nq + t));
  });
}

// The smallest corner sine of a face on a surface, signed by the turn about `normal` (its source triangles' normal):
// 1 for a rectangle or an equilateral triangle (scaled as triangle_scaled_jacobian), <= 0 where the face folds over.
double surface_face_quality(const QuadMesh& mesh, size_t face, const Point3& normal) {
  const auto& V = mesh.vertices;
  const bool quad = face < mesh.quads.size();
  const Index* c = quad ? mesh.quads[face].data() : mesh.triangles[face - mesh.quads.size()].data();
  const int n = quad ? 4 : 3;
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const Point3 to_next = V[c[(k + 1) % n]] - V[c[k]], to_prev = V[c[(k + n - 1) % n]] - V[c[k]];
    const double lengths = to_next.norm() * to_prev.norm();
    worst = std::min(worst, lengths > 0 ? to_next.cross(to_prev).dot(normal) / lengths : 0.0);
  }
  return quad ? worst : worst * 2 / std::sqrt(3.0);
}

double face_quality(const QuadMesh& mesh, size_t face, const SurfaceConstraint* surface) {
  if (surface) return surface_face_quality(mesh, face, surface->face_normals[face]);
  const auto& V = mesh.vertices;
  if (face < mesh.quads.size()) {
    const auto& q = mesh.quads[face];
    return scaled_jacobian(corners(V, q));
  }
  const auto& t = mesh.triangles[face - mesh.quads.size()];
  return triangle_scaled_jacobian(xy(V[t[0]]), xy(V[t[1]]), xy(V[t[2]]));
}

double star_quality(const QuadMesh& mesh, const Csr& faces, size_t v, const SurfaceConstraint* surface) {
  double worst = std::numeric_limits<double>::infinity();
  for (Index f : faces.row(v)) worst = std::min(worst, face_quality(mesh, f, surface));
  return worst;
}

// The vertices smoothing may move: those `fixed` does not mark, in order.
std::vector<uint32_t> movable_vertices(const std::vector<uint8_t>& fixed) {
  std::vector<uint32_t> movable;
  for (size_t v = 0; v < fixed.size(); ++v)
    if (!fixed[v]) movable.push_back(static_cast<uint32_t>(v));
  return movable;
}

// Boundary nodes, ends of tagged edges, nodes on region borders and (on a surface) on feature edges never move.
std::vector<uint8_t> fixed_vertices(const QuadMesh& mesh, const EdgeTopology& topo, const Csr& neighbours,
                                    const SurfaceConstraint* surface) {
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
  if (surface) {
    const double cos_limit = std::cos(surface->max_dihedral_deg * std::numbers::pi / 180);
    for (size_t e = 0; e < topo.edges.size(); ++e) {
      const auto& faces = topo.edge_faces[e];
      if (faces[1] != kNone && surface->face_normals[faces[0]].dot(surface->face_normals[faces[1]]) < cos_limit)
        fixed[topo.edges[e][0]] = fixed[topo.edges[e][1]] = 1;
    }
  }
  for (size_t v = 0; v < fixed.size(); ++v)
    if (neighbours.row(v).empty()) fixed[v] = 1;
  return fixed;
}

}  // namespace

SurfaceConstraint surface_constraint(const QuadMesh& mesh, const TriMesh& input, const SurfaceProjection& projection,
                                     double max_dihedral_deg) {
  SurfaceConstraint c;
  c.projection = &projection;
  c.max_dihedral_deg = max_dihedral_deg;
  const size_t nq = mesh.quads.size(), nf = nq + mesh.triangles.size();
  constexpr Index kUnset = ~Index{0};
  c.host.assign(mesh.vertices.size(), kUnset);
  c.face_normals.resize(nf);
  auto twice_area_normal = [&](int32_t t) {
    const auto& tri = input.triangles[t];
    const auto& V = input.vertices;
    return Point3((V[tri[1]] - V[tri[0]]).cross(V[tri[2]] - V[tri[0]]));
  };
  for (size_t f = 0; f < nf; ++f) {
    const bool quad = f < nq;
    const std::array<int32_t, 2> sources =
        quad ? mesh.quad_sources[f] : std::array<int32_t, 2>{mesh.triangle_sources[f - nq], kNone};
    Point3 normal = Point3::Zero();
    for (int32_t s : sources)
      if (s != kNone) normal += twice_area_normal(s);
    c.face_normals[f] = normal.normalized();
    const Index* corners = quad ? mesh.quads[f].data() : mesh.triangles[f - nq].data();
    for (int k = 0; k < (quad ? 4 : 3); ++k)
      if (c.host[corners[k]] == kUnset && sources[0] != kNone) c.host[corners[k]] = static_cast<Index>(sources[0]);
  }
  for (Index& h : c.host)
    if (h == kUnset) h = 0;  // a vertex of no face never moves
  return c;
}

bool smooth(QuadMesh& mesh, int iterations, SmoothingMethod method, const RunControl& control,
            SurfaceConstraint* surface, int threads) {
  if (iterations <= 0) return true;
  const EdgeTopology topo = build_edge_topology(mesh.vertices.size(), mesh.quads, mesh.triangles);
  const Csr neighbours = vertex_neighbours(mesh.vertices.size(), topo);
  const std::vector<uint8_t> fixed = fixed_vertices(mesh, topo, neighbours, surface);
  // On a surface every position tried is first put back on the input surface (and the vertex's host follows it).
  auto on_surface = [&](size_t v, const Point3& p) {
    if (!surface) return p;
    const SurfaceProjection::Hit hit = surface->projection->project(p, surface->host[v]);
    surface->host[v] = hit.triangle;
    return hit.point;
  };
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
      detail::for_each_block(nv, threads, [&](size_t, size_t begin, size_t end) {
        for (size_t v = begin; v < end; ++v)
          next[v] = fixed[v] ? mesh.vertices[v] : on_surface(v, centre_of_neighbours(mesh.vertices, v));
      });
      mesh.vertices.swap(next);
    }
    return true;
  }

  // Guarded: Gauss–Seidel moves, each kept only if the star stays valid and its worst quality at least the floor (or,
  // below it already, as it was); the classes one after the other, the moves of each class side by side.
  const Csr faces = vertex_faces(mesh);
  // The moving vertices in classes, no two of one class on a common face: a guarded move reads the positions of its
  // star's faces and writes its own vertex.
  const std::vector<uint32_t> movable = movable_vertices(fixed);
  const size_t nq = mesh.quads.size();
  const auto classes = detail::independent_classes(nv, movable, [&](uint32_t v, auto&& visit) {
    for (Index f : faces.row(v)) {
      const bool quad = f < nq;
      const Index* c = quad ? mesh.quads[f].data() : mesh.triangles[f - nq].data();
      for (int k = 0; k < (quad ? 4 : 3); ++k) visit(c[k]);
    }
  });
  const auto move = [&](size_t v) {
    const Point3 old = mesh.vertices[v];
    const Index old_host = surface ? surface->host[v] : 0;
    const double least = std::min(star_quality(mesh, faces, v, surface), kGuardedQualityFloor);
    const Point3 target = centre_of_neighbours(mesh.vertices, v);
    for (double step : {1.0, 0.5, 0.25}) {
      mesh.vertices[v] = on_surface(v, old + step * (target - old));
      const double after = star_quality(mesh, faces, v, surface);
      if (after > 0 && after >= least) return;
    }
    mesh.vertices[v] = old;
    if (surface) surface->host[v] = old_host;
  };
  constexpr size_t kMovesPerBlock = 4096;
  for (int it = 0; it < iterations; ++it) {
    if (!control.keep_going(Stage::kSmoothing, static_cast<size_t>(it), static_cast<size_t>(iterations))) return false;
    for (const auto& moving : classes) {
      detail::for_each_block(
          moving.size(), threads,
          [&](size_t, size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) move(moving[i]);
          },
          kMovesPerBlock);
    }
  }
  return true;
}

size_t descend_on_smoothed_quads(QuadMesh& mesh, const FieldView& field, const RunControl& control, int threads) {
  const size_t nv = mesh.vertices.size();
  if (nv == 0 || mesh.quads.empty()) return 0;
  const EdgeTopology topo = build_edge_topology(nv, mesh.quads, mesh.triangles);
  const std::vector<uint32_t> movable =
      movable_vertices(fixed_vertices(mesh, topo, vertex_neighbours(nv, topo), nullptr));
  std::vector<Point2> at(nv);
  for (size_t v = 0; v < nv; ++v) at[v] = xy(mesh.vertices[v]);
  // Eq. 7's direction of each quad where the metrics read it (at its centroid, on its sources), for each corner.
  std::vector<Point2> corner_direction(4 * mesh.quads.size());
  detail::for_each_block(mesh.quads.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      const auto sources = mesh.quad_sources.empty() ? std::array<int32_t, 2>{kNone, kNone} : mesh.quad_sources[f];
      const Point2 d = field.in_plane(corners(at, mesh.quads[f]), sources[0], sources[1]);
      std::fill_n(corner_direction.begin() + static_cast<std::ptrdiff_t>(4 * f), 4, d);
    }
  });
  const size_t moves = detail::descend_on_quads(at, movable, mesh.quads, mesh.triangles, corner_direction,
                                                kSmoothedDescent, threads, &control);
  for (uint32_t v : movable) mesh.vertices[v] = Point3(at[v].x(), at[v].y(), mesh.vertices[v].z());
  return moves;
}

}  // namespace quadify
