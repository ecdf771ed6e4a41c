#include "quadify/field/surface_harmonic.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <string>

#include "quadify/field/boundary.hpp"
#include "quadify/geometry.hpp"
#include "quadify/numerical/linear_solve.hpp"
#include "quadify/surface.hpp"
#include "release.hpp"

namespace quadify {
namespace {

using Complex = std::complex<double>;

Status cancelled_status() { return Status::cancelled("cancelled while solving the surface harmonic field"); }

// ---------------------------------------------------------------------------------------------------------------
// Vertex tangent spaces (angle sums)

// Per corner c = 3·t + k (vertex triangles[t][k]): its interior angle, and the angle of its outgoing side
// (triangles[t][k] → triangles[t][k + 1]) in the vertex's tangent space; per vertex the scale of its angles.
struct TangentSpaces {
  std::vector<double> corner_angle;
  std::vector<double> out_angle;
  std::vector<double> scale;

  // The angle of the side into corner c's vertex from the corner's third vertex, i.e. of the edge from the
  // vertex to triangles[t][k + 2], in the vertex's space.
  double other_side_angle(size_t c, Index vertex) const { return out_angle[c] + scale[vertex] * corner_angle[c]; }
};

double corner_angle(const Point3& at, const Point3& b, const Point3& c) {
  const Point3 u = b - at, v = c - at;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// The corner of triangle t at vertex v (0, 1 or 2), or -1.
int corner_of(const std::array<Index, 3>& t, Index v) { return t[0] == v ? 0 : t[1] == v ? 1 : t[2] == v ? 2 : -1; }

TangentSpaces tangent_spaces(const TriMesh& mesh, const TriAdjacency& adjacency,
                             const std::vector<std::vector<uint32_t>>& corners_of) {
  const std::vector<Point3>& vertices = mesh.vertices;
  const std::vector<std::array<Index, 3>>& triangles = mesh.triangles;
  const size_t nt = triangles.size(), nv = vertices.size();
  TangentSpaces s;
  s.corner_angle.resize(3 * nt);
  s.out_angle.assign(3 * nt, 0.0);
  s.scale.assign(nv, 1.0);
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = triangles[t];
    for (int k = 0; k < 3; ++k)
      s.corner_angle[3 * t + k] =
          corner_angle(vertices[tri[k]], vertices[tri[(k + 1) % 3]], vertices[tri[(k + 2) % 3]]);
  }
  // Counter-clockwise around v the next corner is across the side into v (tri[k + 2] → v), clockwise the previous
  // one across v's outgoing side; a neighbour that does not continue the fan (kNone, or not oriented alike) ends it.
  auto ccw = [&](uint32_t c, Index v) -> int64_t {
    const size_t t = c / 3, k = c % 3;
    const int32_t u = adjacency.neighbor[t][(k + 2) % 3];
    if (u == kNone) return -1;
    const int ku = corner_of(triangles[u], v);
    if (ku < 0 || triangles[u][(ku + 1) % 3] != triangles[t][(k + 2) % 3]) return -1;
    return 3 * static_cast<int64_t>(u) + ku;
  };
  auto cw = [&](uint32_t c, Index v) -> int64_t {
    const size_t t = c / 3, k = c % 3;
    const int32_t u = adjacency.neighbor[t][k];
    if (u == kNone) return -1;
    const int ku = corner_of(triangles[u], v);
    if (ku < 0 || triangles[u][(ku + 2) % 3] != triangles[t][(k + 1) % 3]) return -1;
    return 3 * static_cast<int64_t>(u) + ku;
  };
  std::vector<uint8_t> visited(3 * nt, 0);
  std::vector<uint32_t> fan;
  for (size_t v = 0; v < nv; ++v) {
    const auto& corners = corners_of[v];
    if (corners.empty()) continue;
    double sum = 0;
    int fans = 0;
    bool closed = false;
    fan.clear();
    for (uint32_t first : corners) {
      if (visited[first]) continue;
      ++fans;
      // Back to the fan's clockwise end (or once round, for a closed fan).
      uint32_t start = first;
      closed = false;
      for (size_t steps = 0; steps < corners.size(); ++steps) {
        const int64_t prev = cw(start, static_cast<Index>(v));
        if (prev < 0) break;
        if (static_cast<uint32_t>(prev) == first) {
          closed = true;
          break;
        }
        start = static_cast<uint32_t>(prev);
      }
      if (closed) start = first;
      for (int64_t c = start; c >= 0 && !visited[c];) {
        visited[c] = 1;
        s.out_angle[c] = sum;  // unscaled for now
        sum += s.corner_angle[c];
        fan.push_back(static_cast<uint32_t>(c));
        c = ccw(static_cast<uint32_t>(c), static_cast<Index>(v));
      }
    }
    // One closed fan: a cone, flattened by scaling its angles to 2π. Open fans flatten as they are.
    if (fans == 1 && closed && sum > 0) s.scale[v] = 2 * M_PI / sum;
    for (uint32_t c : fan) s.out_angle[c] *= s.scale[v];
  }
  return s;
}

// ---------------------------------------------------------------------------------------------------------------
// The direction of a solved value as a 3D vector

// The direction at angle φ of vertex v's space as a vector in the plane of the triangle whose corner at v spans φ
// (or comes nearest to it), turned from that corner's outgoing side by the corner's unscaled angle.
Point3 to_vector(const TriMesh& mesh, const std::vector<Point3>& normals, const TangentSpaces& s,
                 const std::vector<uint32_t>& corners, Index v, double phi, int n) {
  const std::vector<Point3>& vertices = mesh.vertices;
  const std::vector<std::array<Index, 3>>& triangles = mesh.triangles;
  double best_miss = std::numeric_limits<double>::infinity();
  uint32_t best_corner = corners.front();
  double best_offset = 0;
  for (int m = 0; m < n; ++m) {  // the n directions of an n-direction field
    const double a = phi + 2 * M_PI * m / n;
    for (uint32_t c : corners) {
      // How far (cyclically) a lies outside the corner's span [start, start + span].
      const double span = s.scale[v] * s.corner_angle[c];
      double offset = std::fmod(a - s.out_angle[c], 2 * M_PI);
      if (offset < 0) offset += 2 * M_PI;
      double miss = 0;
      if (offset > span) {
        miss = std::min(offset - span, 2 * M_PI - offset);
        if (2 * M_PI - offset < offset - span) offset -= 2 * M_PI;  // just before the corner's start
      }
      if (miss < best_miss) {
        best_miss = miss;
        best_corner = c;
        best_offset = offset;
      }
    }
  }
  const size_t t = best_corner / 3, k = best_corner % 3;
  const Point3 side = (vertices[triangles[t][(k + 1) % 3]] - vertices[v]).normalized();
  const double beta = best_offset / s.scale[v];
  return std::cos(beta) * side + std::sin(beta) * normals[t].cross(side);
}

}  // namespace

Status surface_harmonic_field(const TriMesh& mesh, const TriAdjacency& adjacency, const SurfaceHarmonicOptions& options,
                              const RunControl& control, std::vector<Point3>& values, HarmonicStats* stats) {
  const std::vector<Point3>& vertices = mesh.vertices;
  const std::vector<std::array<Index, 3>>& triangles = mesh.triangles;
  const std::vector<TaggedEdge>& tagged_edges = mesh.tagged_edges;
  constexpr size_t kSteps = 4;
  const size_t nv = vertices.size(), nt = triangles.size();
  const EdgeTopology& topology = adjacency.topology;
  const int power = options.averaging == Averaging::kCross ? 4 : 1;
  values.assign(nv, Point3::Zero());
  if (stats) *stats = HarmonicStats{};

  std::vector<std::vector<uint32_t>> corners_of(nv);
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) corners_of[triangles[t][k]].push_back(static_cast<uint32_t>(3 * t + k));
  const TangentSpaces spaces = tangent_spaces(mesh, adjacency, corners_of);
  const std::vector<Point3> normals = triangle_normals(mesh);

  // Per edge: its vertices a → b as its first triangle runs them, the angles θ_ab, θ_ba and the cotangent weight.
  const size_t ne = topology.edges.size();
  std::vector<std::array<Index, 2>> run(ne);
  std::vector<std::array<double, 2>> angle(ne);
  std::vector<double> weight(ne, 0.0);
  std::vector<uint8_t> seen(ne, 0);
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int32_t e = topology.edge_of(t, k);
      const Index a = tri[k], b = tri[(k + 1) % 3], c = tri[(k + 2) % 3];
      weight[e] += 0.5 * cotangent(vertices[c], vertices[a], vertices[b]);
      if (seen[e]) continue;
      seen[e] = 1;
      run[e] = {a, b};
      angle[e] = {spaces.out_angle[3 * t + k], spaces.other_side_angle(3 * t + (k + 1) % 3, b)};
    }
  }
  if (!control.keep_going(Stage::kField, 1, kSteps)) return cancelled_status();

  // The constraints: z at a vertex of a held edge is the normalised sum of its held edges' tangents.
  std::vector<uint8_t> held = surface_constraint_edges(mesh, topology, options.max_dihedral_deg);
  std::vector<Complex> sum(nv, 0.0);
  std::vector<uint8_t> fixed(nv, 0);
  auto hold = [&](size_t e, bool reversed) {
    const auto [a, b] = run[e];
    // The tangent a → b at a is θ_ab, at b it is θ_ba + π (reversed: b → a, each turned by π).
    const double flip = reversed ? M_PI : 0.0;
    sum[a] += std::polar(1.0, power * (angle[e][0] + flip));
    sum[b] += std::polar(1.0, power * (angle[e][1] + M_PI + flip));
    fixed[a] = fixed[b] = 1;
  };
  for (size_t e = 0; e < ne; ++e)
    if (held[e] && seen[e]) hold(e, false);
  if (options.align_to_tagged_edges) {
    for (const TaggedEdge& te : tagged_edges) {
      if (te.v0 >= nv || te.v1 >= nv) continue;
      const int32_t e = find_edge(topology, te.v0, te.v1);
      if (e == kNone || held[e] || !seen[e] || topology.edge_face_count[e] != 2) continue;
      held[e] = 1;
      hold(static_cast<size_t>(e), run[e][0] != te.v0);
    }
  }
  std::vector<Complex> z(nv, 0.0);
  for (size_t v = 0; v < nv; ++v) {
    const double length = std::abs(sum[v]);
    if (fixed[v] && length > 1e-9) z[v] = sum[v] / length;  // cancelled: held to zero
  }
  detail::release(sum);

  // Every connected part needs a held vertex (union-find over the triangles).
  std::vector<uint32_t> parent(nt);
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (size_t e = 0; e < ne; ++e)
    if (topology.edge_face_count[e] == 2)
      parent[root(static_cast<uint32_t>(topology.edge_faces[e][0]))] =
          root(static_cast<uint32_t>(topology.edge_faces[e][1]));
  std::vector<uint8_t> part_held(nt, 0);
  for (size_t t = 0; t < nt; ++t)
    for (Index v : triangles[t])
      if (fixed[v]) part_held[root(static_cast<uint32_t>(t))] = 1;
  FaultList faults;
  for (size_t t = 0; t < nt; ++t) {  // each part named by its first triangle
    const uint32_t r = root(static_cast<uint32_t>(t));
    if (part_held[r]) continue;
    part_held[r] = 1;
    faults.add(FaultKind::kBadOption, -1,
               "field: the harmonic surface field needs a boundary, feature or tagged edge to align to on every "
               "connected part; the part containing triangle " +
                   std::to_string(t) + " has none");
  }
  if (!faults.empty()) return faults.to_status();

  // Unknowns: vertices of some triangle that are not held; x and y of each, interleaved.
  std::vector<int> unknown(nv, -1);
  int n = 0;
  for (size_t v = 0; v < nv; ++v)
    if (!corners_of[v].empty() && !fixed[v]) unknown[v] = n++;
  if (stats) stats->unknowns = static_cast<size_t>(n);
  if (n > 0) {
    std::vector<int> outer(2 * static_cast<size_t>(n) + 1, 1);
    outer[0] = 0;
    for (size_t e = 0; e < ne; ++e) {
      const int ia = unknown[topology.edges[e][0]], ib = unknown[topology.edges[e][1]];
      if (weight[e] == 0 || ia < 0 || ib < 0) continue;
      for (int i : {ia, ib})
        for (int r = 0; r < 2; ++r) outer[2 * i + r + 1] += 2;
    }
    for (int i = 0; i < 2 * n; ++i) outer[i + 1] += outer[i];
    std::vector<std::pair<int, double>> entries(static_cast<size_t>(outer[2 * n]));
    std::vector<int> next(outer.begin(), outer.end() - 1);
    for (int i = 0; i < 2 * n; ++i) entries[next[i]++] = {i, 0.0};  // the diagonal, summed below
    Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(2 * n, 2);
    // The complex entry c of row vertex i, column vertex j, as its 2 × 2 real block [[Re c, −Im c], [Im c, Re c]].
    auto add_block = [&](int i, int j, Complex c) {
      entries[next[2 * i]++] = {2 * j, c.real()};
      entries[next[2 * i]++] = {2 * j + 1, -c.imag()};
      entries[next[2 * i + 1]++] = {2 * j, c.imag()};
      entries[next[2 * i + 1]++] = {2 * j + 1, c.real()};
    };
    auto add_rhs = [&](int i, Complex value) {
      rhs(2 * i, 0) += value.real(), rhs(2 * i + 1, 0) += value.imag();
      rhs(2 * i, 1) -= value.imag(), rhs(2 * i + 1, 1) += value.real();  // i·value: the same solve, turned 90°
    };
    for (size_t e = 0; e < ne; ++e) {
      const double w = weight[e];
      if (w == 0 || !seen[e]) continue;
      const auto [a, b] = run[e];
      const int ia = unknown[a], ib = unknown[b];
      // w |z_b − ρ z_a|²: L_aa = L_bb = w, L_ba = −w ρ, L_ab = −w ρ̄.
      const Complex rho = std::polar(1.0, power * (angle[e][1] + M_PI - angle[e][0]));
      for (int i : {ia, ib}) {
        if (i < 0) continue;
        entries[outer[2 * i]].second += w;
        entries[outer[2 * i + 1]].second += w;
      }
      if (ia >= 0 && ib >= 0) {
        add_block(ia, ib, -w * std::conj(rho));
        add_block(ib, ia, -w * rho);
      } else if (ia >= 0) {
        add_rhs(ia, w * std::conj(rho) * z[b]);
      } else if (ib >= 0) {
        add_rhs(ib, w * rho * z[a]);
      }
    }
    numerical::SparseRowMatrix full = numerical::from_rows(2 * n, 2 * n, outer, entries);
    detail::release(entries);
    if (!control.keep_going(Stage::kField, 2, kSteps)) return cancelled_status();
    Eigen::MatrixX2d x = Eigen::MatrixX2d::Zero(2 * n, 2);
    numerical::SolveStats solved;
    const Status status =
        numerical::solve_symmetric(full, rhs, x, options.solver.solver,
                                   {options.solver.tolerance, options.solver.max_iterations}, control, &solved);
    if (status.code() == StatusCode::kCancelled) return cancelled_status();
    if (!status.is_ok()) return {status.code(), "surface harmonic field: " + status.message()};
    if (stats) {
      stats->nonzeros = solved.nonzeros;
      stats->iterations = solved.iterations;
      stats->levels = solved.levels;
    }
    for (size_t v = 0; v < nv; ++v)
      if (unknown[v] >= 0) z[v] = Complex(x(2 * unknown[v], 0), x(2 * unknown[v] + 1, 0));
  }
  if (!control.keep_going(Stage::kField, 3, kSteps)) return cancelled_status();

  for (size_t v = 0; v < nv; ++v) {
    const double length = std::abs(z[v]);
    if (corners_of[v].empty() || !(length > 1e-9)) continue;
    values[v] =
        length * to_vector(mesh, normals, spaces, corners_of[v], static_cast<Index>(v), std::arg(z[v]) / power, power);
  }
  control.keep_going(Stage::kField, kSteps, kSteps);
  return Status::ok();
}

}  // namespace quadify
