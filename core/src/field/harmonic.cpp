#include "quadify/field/harmonic.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "quadify/geometry.hpp"
#include "quadify/numerical/linear_solve.hpp"
#include "release.hpp"

namespace quadify {
namespace {

Status cancelled_status() { return Status::cancelled("cancelled while solving the boundary field"); }

}  // namespace

Status solve_harmonic(const TriMesh& mesh, const EdgeTopology& topology, const std::vector<uint8_t>& fixed,
                      std::vector<Point2>& values, const std::vector<SoftConstraint>& soft,
                      const HarmonicOptions& options, const RunControl& control, HarmonicStats* stats) {
  constexpr size_t kSteps = 4;
  const size_t nv = mesh.vertices.size();
  if (fixed.size() != nv || values.size() != nv) {
    return {StatusCode::kInvalidArgument, "solve_harmonic: fixed and values need one entry per vertex"};
  }
  // Unknowns: vertices of some triangle that are not held.
  std::vector<uint8_t> used(nv, 0);
  for (const auto& t : mesh.triangles)
    for (Index v : t) used[v] = 1;
  std::vector<int> unknown(nv, -1);
  int n = 0;
  for (size_t v = 0; v < nv; ++v)
    if (used[v] && !fixed[v]) unknown[v] = n++;
  if (stats) *stats = HarmonicStats{static_cast<size_t>(n), 0, 0};
  if (n == 0) return Status::ok();

  // P1 stiffness: edge (b, c) weighs ½ Σ cot of the angles opposite it (the cotangent Laplacian).
  std::vector<double> weight(topology.edges.size(), 0.0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const Index a = tri[k], b = tri[(k + 1) % 3], c = tri[(k + 2) % 3];
      weight[topology.edge_of(t, (k + 1) % 3)] +=
          0.5 * cotangent(xy(mesh.vertices[a]), xy(mesh.vertices[b]), xy(mesh.vertices[c]));
    }
  }
  if (!control.keep_going(Stage::kField, 1, kSteps)) return cancelled_status();

  // The rows of the unknowns (diagonal first, then free neighbours); held neighbours move to the right.
  std::vector<int> outer(static_cast<size_t>(n) + 1, 1);
  outer[0] = 0;
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const int ia = unknown[topology.edges[e][0]], ib = unknown[topology.edges[e][1]];
    if (weight[e] != 0 && ia >= 0 && ib >= 0) {
      ++outer[ia + 1];
      ++outer[ib + 1];
    }
  }
  for (const SoftConstraint& s : soft)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l)
        if (l != k && unknown[s.vertices[k]] >= 0 && unknown[s.vertices[l]] >= 0) ++outer[unknown[s.vertices[k]] + 1];
  for (int i = 0; i < n; ++i) outer[i + 1] += outer[i];
  std::vector<std::pair<int, double>> entries(static_cast<size_t>(outer[n]));
  std::vector<int> next(outer.begin(), outer.end() - 1);
  for (int i = 0; i < n; ++i) entries[next[i]++] = {i, 0.0};  // the diagonal, summed below
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(n, 2);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const double w = weight[e];
    if (w == 0) continue;
    const Index a = topology.edges[e][0], b = topology.edges[e][1];
    const int ia = unknown[a], ib = unknown[b];
    if (ia >= 0) entries[outer[ia]].second += w;
    if (ib >= 0) entries[outer[ib]].second += w;
    if (ia >= 0 && ib >= 0) {
      entries[next[ia]++] = {ib, -w};
      entries[next[ib]++] = {ia, -w};
    } else if (ia >= 0) {
      rhs.row(ia) += w * values[b].transpose();
    } else if (ib >= 0) {
      rhs.row(ib) += w * values[a].transpose();
    }
  }
  for (const SoftConstraint& s : soft) {  // ½ λ |β·z − value|²: λ ββᵀ on the matrix, λ β value on the right
    for (int k = 0; k < 3; ++k) {
      const int ik = unknown[s.vertices[k]];
      if (ik < 0) continue;
      const double wk = s.weight * s.barycentric[k];
      rhs.row(ik) += wk * s.value.transpose();
      for (int l = 0; l < 3; ++l) {
        const int il = unknown[s.vertices[l]];
        if (il < 0) {
          rhs.row(ik) -= wk * s.barycentric[l] * values[s.vertices[l]].transpose();
        } else if (il == ik) {
          entries[outer[ik]].second += wk * s.barycentric[k];
        } else {
          entries[next[ik]++] = {il, wk * s.barycentric[l]};
        }
      }
    }
  }
  detail::release(weight);
  numerical::SparseRowMatrix full = numerical::from_rows(n, n, outer, entries);
  detail::release(entries);
  if (!control.keep_going(Stage::kField, 2, kSteps)) return cancelled_status();

  Eigen::MatrixX2d z(n, 2);
  for (size_t v = 0; v < nv; ++v)
    if (unknown[v] >= 0) z.row(unknown[v]) = values[v].transpose();  // the iterative solvers' starting point
  numerical::SolveStats solved;
  const Status status = numerical::solve_symmetric(full, rhs, z, options.solver,
                                                   {options.tolerance, options.max_iterations}, control, &solved);
  if (status.code() == StatusCode::kCancelled) return cancelled_status();
  if (!status.is_ok()) return {status.code(), "boundary field: " + status.message()};
  if (stats) {
    stats->nonzeros = solved.nonzeros;
    stats->iterations = solved.iterations;
    stats->levels = solved.levels;
  }
  for (size_t v = 0; v < nv; ++v)
    if (unknown[v] >= 0) values[v] = z.row(unknown[v]).transpose();
  control.keep_going(Stage::kField, kSteps, kSteps);
  return Status::ok();
}

Status boundary_harmonic_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldSamples& samples,
                               const BoundaryFieldOptions& options, const RunControl& control, DirectionField& out) {
  const size_t nv = mesh.vertices.size();
  const EdgeTopology& topology = adjacency.topology;
  std::vector<Point2> sum(nv, Point2::Zero());
  std::vector<uint8_t> fixed(nv, 0);
  auto hold_along = [&](Index a, Index b) {
    const Point2 d = xy(mesh.vertices[b]) - xy(mesh.vertices[a]);
    if (!(d.squaredNorm() > 0)) return;
    const Point2 encoded = encode_direction(d.normalized(), options.averaging);
    sum[a] += encoded;
    sum[b] += encoded;
    fixed[a] = fixed[b] = 1;
  };
  // Boundary sides as the (counter-clockwise) triangles run them, as boundary_samples does.
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (topology.edge_face_count[topology.edge_of(t, k)] == 1)
        hold_along(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]);
    }
  }
  if (options.align_to_tagged_edges) {  // interior tagged edges (boundary ones are held already)
    for (const TaggedEdge& e : mesh.tagged_edges) {
      if (e.v0 >= nv || e.v1 >= nv) continue;
      const int32_t id = find_edge(topology, e.v0, e.v1);
      if (id != kNone && topology.edge_face_count[id] == 2) hold_along(e.v0, e.v1);
    }
  }
  std::vector<Point2> values(nv, Point2::Zero());
  for (size_t v = 0; v < nv; ++v) {
    const double length = sum[v].norm();
    if (fixed[v] && length > 1e-9) values[v] = sum[v] / length;  // cancelled: held to zero
  }
  detail::release(sum);

  TriangleLocator locator(mesh);
  std::vector<SoftConstraint> soft;
  if (samples.points.size() == samples.directions.size()) {
    for (size_t k = 0; k < samples.points.size(); ++k) {
      const Point2& p = samples.points[k];
      const Point2& d = samples.directions[k];
      if (!p.allFinite() || !d.allFinite() || !(d.squaredNorm() > 0)) continue;
      const TriangleLocator::Location at = locator.locate(p);
      if (at.triangle == kNone) continue;
      SoftConstraint c;
      c.vertices = mesh.triangles[static_cast<size_t>(at.triangle)];
      c.barycentric = at.barycentric;
      c.value = encode_direction(d.normalized(), options.averaging);
      c.weight = options.sample_weight;
      soft.push_back(c);
    }
  }
  const Status status = solve_harmonic(mesh, topology, fixed, values, soft, options.solver, control);
  if (!status.is_ok()) return status;
  out = DirectionField::from_vertex_values(std::move(locator), std::move(values), options.averaging);
  return Status::ok();
}

}  // namespace quadify
