#include "quadify/cross_field.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <string>

namespace quadify {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Triplet = Eigen::Triplet<double, int>;

// cot of the angle at a between sides a→b and a→c (either orientation).
double cotangent(const Point& a, const Point& b, const Point& c) {
  const Point u = b - a, v = c - a;
  const double cross = std::abs(u.x() * v.y() - u.y() * v.x());
  return cross > 0 ? u.dot(v) / cross : 0.0;
}

Status cancelled_status() { return Status::cancelled("cancelled while solving the boundary field"); }

// Conjugate gradients on both columns from the values given, polling `control` every few hundred iterations.
template <typename Solver>
Status iterate(Solver& cg, const SparseMatrix& A, const Eigen::MatrixX2d& rhs, const std::vector<int>& unknown,
               const std::vector<Point>& values, const HarmonicOptions& options, const RunControl& control,
               Eigen::MatrixX2d& z, HarmonicStats* stats) {
  constexpr size_t kSteps = 4;
  cg.compute(A);
  if (cg.info() != Eigen::Success) {
    return {StatusCode::kInternal, "boundary field: the preconditioner could not be built"};
  }
  if (!control.keep_going(Stage::kField, 3, kSteps)) return cancelled_status();
  cg.setTolerance(options.tolerance);
  constexpr int kChunk = 200;  // iterations between polls (each poll restarts the iteration from its result)
  int total = 0;
  for (int c = 0; c < 2; ++c) {
    Eigen::VectorXd x(A.rows());
    for (size_t v = 0; v < unknown.size(); ++v)
      if (unknown[v] >= 0) x[unknown[v]] = values[v][c];
    for (;;) {
      cg.setMaxIterations(std::min(kChunk, std::max(1, options.max_iterations - total)));
      x = cg.solveWithGuess(rhs.col(c), x);
      total += static_cast<int>(cg.iterations());
      if (cg.info() == Eigen::Success) break;
      if (total >= options.max_iterations) {
        return {StatusCode::kInternal, "boundary field: conjugate gradients did not converge in " +
                                           std::to_string(options.max_iterations) + " iterations"};
      }
      if (!control.keep_going(Stage::kField, 3, kSteps)) return cancelled_status();
    }
    z.col(c) = x;
  }
  if (stats) {
    stats->nonzeros = static_cast<size_t>(A.nonZeros());
    stats->iterations = total;
  }
  return Status::ok();
}

// ---------------------------------------------------------------------------------------------------------------
// Smoothed-aggregation algebraic multigrid (Vaněk, Mandel and Brezina 1996), a V-cycle preconditioning CG.

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

class AggregationMultigrid {
 public:
  // Builds the levels from the full symmetric matrix; false once `control` asks to stop.
  bool build(RowMatrix A, const RunControl& control) {
    constexpr int kCoarsest = 2000, kMaxLevels = 25;
    levels_.clear();
    for (;;) {
      Level level;
      level.A = std::move(A);
      const int n = static_cast<int>(level.A.rows());
      Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
      double radius = 0;  // Gershgorin bound on the spectral radius of D⁻¹A
      for (int i = 0; i < n; ++i) {
        double row_sum = 0;
        for (RowMatrix::InnerIterator it(level.A, i); it; ++it) {
          if (it.col() == i) diagonal[i] = it.value();
          row_sum += std::abs(it.value());
        }
        radius = std::max(radius, row_sum / diagonal[i]);
      }
      level.inverse_diagonal = diagonal.cwiseInverse();
      level.omega = 4 / (3 * radius);
      std::vector<int> aggregate;
      const int aggregates = static_cast<int>(levels_.size()) + 1 < kMaxLevels && n > kCoarsest
                                 ? aggregate_nodes(level.A, diagonal, aggregate)
                                 : n;
      if (aggregates >= 0.9 * n) {  // small enough, or no longer coarsening: solve it directly
        coarsest_.compute(Eigen::SparseMatrix<double>(level.A));
        levels_.push_back(std::move(level));
        return coarsest_.info() == Eigen::Success;
      }
      // P = (I − ω D⁻¹ A)·T, T the piecewise-constant prolongator of the aggregates.
      std::vector<Triplet> entries;
      std::vector<std::pair<int, double>> row;
      for (int i = 0; i < n; ++i) {
        row.assign(1, {aggregate[i], 1.0});
        const double scale = level.omega * level.inverse_diagonal[i];
        for (RowMatrix::InnerIterator it(level.A, i); it; ++it)
          row.emplace_back(aggregate[it.col()], -scale * it.value());
        std::sort(row.begin(), row.end());
        for (size_t k = 0; k < row.size();) {
          double sum = 0;
          const int col = row[k].first;
          for (; k < row.size() && row[k].first == col; ++k) sum += row[k].second;
          if (sum != 0) entries.emplace_back(i, col, sum);
        }
      }
      level.P.resize(n, aggregates);
      level.P.setFromTriplets(entries.begin(), entries.end());
      const RowMatrix AP = level.A * level.P;
      A = RowMatrix(level.P.transpose() * AP);
      levels_.push_back(std::move(level));
      if (control.cancelled && control.cancelled()) return false;
    }
  }

  // z = M⁻¹ r: one V-cycle from zero.
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) const { cycle(0, r, z); }
  size_t levels() const { return levels_.size(); }

 private:
  struct Level {
    RowMatrix A, P;  // P: to this level from the next (coarser) one
    Eigen::VectorXd inverse_diagonal;
    double omega = 1;  // damping of the prolongator smoothing and of the Jacobi smoother
  };

  // Standard three-phase aggregation over the strong couplings; returns the number of aggregates.
  static int aggregate_nodes(const RowMatrix& A, const Eigen::VectorXd& diagonal, std::vector<int>& aggregate) {
    constexpr double kStrength = 0.08;
    const int n = static_cast<int>(A.rows());
    auto strong = [&](int i, int j, double a) {
      return i != j && std::abs(a) >= kStrength * std::sqrt(diagonal[i] * diagonal[j]);
    };
    aggregate.assign(n, -1);
    int count = 0;
    for (int i = 0; i < n; ++i) {  // 1: a node whose strong neighbours are all free takes them all
      if (aggregate[i] >= 0) continue;
      bool free = true;
      for (RowMatrix::InnerIterator it(A, i); it && free; ++it)
        free = !strong(i, static_cast<int>(it.col()), it.value()) || aggregate[it.col()] < 0;
      if (!free) continue;
      aggregate[i] = count;
      for (RowMatrix::InnerIterator it(A, i); it; ++it)
        if (strong(i, static_cast<int>(it.col()), it.value())) aggregate[it.col()] = count;
      ++count;
    }
    const std::vector<int> first = aggregate;
    for (int i = 0; i < n; ++i) {  // 2: the rest join the aggregate of their strongest aggregated neighbour
      if (aggregate[i] >= 0) continue;
      double best = 0;
      for (RowMatrix::InnerIterator it(A, i); it; ++it) {
        const int j = static_cast<int>(it.col());
        if (strong(i, j, it.value()) && first[j] >= 0 && std::abs(it.value()) > best) {
          best = std::abs(it.value());
          aggregate[i] = first[j];
        }
      }
    }
    for (int i = 0; i < n; ++i) {  // 3: what is left forms aggregates with its free neighbours
      if (aggregate[i] >= 0) continue;
      aggregate[i] = count;
      for (RowMatrix::InnerIterator it(A, i); it; ++it)
        if (aggregate[it.col()] < 0 && strong(i, static_cast<int>(it.col()), it.value())) aggregate[it.col()] = count;
      ++count;
    }
    return count;
  }

  void cycle(size_t l, const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
    constexpr int kSweeps = 2;  // damped Jacobi before and after the coarse correction (symmetric)
    const Level& level = levels_[l];
    if (l + 1 == levels_.size()) {
      x = coarsest_.solve(b);
      return;
    }
    x = level.omega * level.inverse_diagonal.cwiseProduct(b);
    for (int s = 1; s < kSweeps; ++s) x += level.omega * level.inverse_diagonal.cwiseProduct(b - level.A * x);
    const Eigen::VectorXd coarse_b = level.P.transpose() * (b - level.A * x);
    Eigen::VectorXd coarse_x;
    cycle(l + 1, coarse_b, coarse_x);
    x += level.P * coarse_x;
    for (int s = 0; s < kSweeps; ++s) x += level.omega * level.inverse_diagonal.cwiseProduct(b - level.A * x);
  }

  std::vector<Level> levels_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarsest_;
};

// Preconditioned conjugate gradients for A x = b from x as given; polls `control` every 16 iterations.
Status multigrid_cg(const RowMatrix& A, const AggregationMultigrid& M, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                    const HarmonicOptions& options, const RunControl& control, int& iterations) {
  const double b_norm = b.norm();
  if (b_norm == 0) {
    x.setZero();
    return Status::ok();
  }
  Eigen::VectorXd r = b - A * x, z, p, Ap;
  if (r.norm() <= options.tolerance * b_norm) return Status::ok();
  M.apply(r, z);
  p = z;
  double rz = r.dot(z);
  for (int k = 1;; ++k) {
    Ap = A * p;
    const double alpha = rz / p.dot(Ap);
    x += alpha * p;
    r -= alpha * Ap;
    ++iterations;
    if (r.norm() <= options.tolerance * b_norm) return Status::ok();
    if (iterations >= options.max_iterations || !std::isfinite(alpha)) {
      return {StatusCode::kInternal, "boundary field: multigrid conjugate gradients did not converge in " +
                                         std::to_string(iterations) + " iterations"};
    }
    if (k % 16 == 0 && control.cancelled && control.cancelled()) return cancelled_status();
    M.apply(r, z);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
}

}  // namespace

Status solve_harmonic(const TriMesh& mesh, const EdgeTopology& topology, const std::vector<uint8_t>& fixed,
                      std::vector<Point>& values, const std::vector<SoftConstraint>& soft,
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
      weight[topology.edge_of(t, (k + 1) % 3)] += 0.5 * cotangent(mesh.vertices[a], mesh.vertices[b], mesh.vertices[c]);
    }
  }
  if (!control.keep_going(Stage::kField, 1, kSteps)) return cancelled_status();

  // The rows of the unknowns; held neighbours move to the right-hand side. Lower triangle only.
  std::vector<Triplet> entries;
  entries.reserve(static_cast<size_t>(n) + topology.edges.size() + 6 * soft.size());
  std::vector<double> diagonal(static_cast<size_t>(n), 0.0);
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(n, 2);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const double w = weight[e];
    if (w == 0) continue;
    const Index a = topology.edges[e][0], b = topology.edges[e][1];
    const int ia = unknown[a], ib = unknown[b];
    if (ia >= 0) diagonal[ia] += w;
    if (ib >= 0) diagonal[ib] += w;
    if (ia >= 0 && ib >= 0) {
      entries.emplace_back(std::max(ia, ib), std::min(ia, ib), -w);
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
          diagonal[ik] += wk * s.barycentric[k];
        } else if (il < ik) {
          entries.emplace_back(ik, il, wk * s.barycentric[l]);
        }
      }
    }
  }
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, diagonal[i]);
  SparseMatrix A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  entries = {};
  diagonal = {};
  if (!control.keep_going(Stage::kField, 2, kSteps)) return cancelled_status();

  Eigen::MatrixX2d z(n, 2);
  if (options.solver == HarmonicSolver::kCholesky) {
    Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
    ldlt.analyzePattern(A);
    if (!control.keep_going(Stage::kField, 2, kSteps)) return cancelled_status();
    ldlt.factorize(A);
    if (ldlt.info() != Eigen::Success) {
      return {StatusCode::kInternal, "boundary field: the stiffness matrix could not be factorised"};
    }
    if (!control.keep_going(Stage::kField, 3, kSteps)) return cancelled_status();
    z = ldlt.solve(rhs);
    if (stats) stats->nonzeros = static_cast<size_t>(ldlt.matrixL().nestedExpression().nonZeros());
  } else if (options.solver == HarmonicSolver::kConjugateGradient) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower, Eigen::IncompleteCholesky<double, Eigen::Lower>> cg;
    const Status status = iterate(cg, A, rhs, unknown, values, options, control, z, stats);
    if (!status.is_ok()) return status;
  } else if (options.solver == HarmonicSolver::kConjugateGradientDiagonal) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower, Eigen::DiagonalPreconditioner<double>> cg;
    const Status status = iterate(cg, A, rhs, unknown, values, options, control, z, stats);
    if (!status.is_ok()) return status;
  } else {
    RowMatrix full = A.selfadjointView<Eigen::Lower>();
    A = SparseMatrix();
    AggregationMultigrid multigrid;
    if (!multigrid.build(full, control)) return cancelled_status();
    if (!control.keep_going(Stage::kField, 3, kSteps)) return cancelled_status();
    int iterations = 0;
    for (int c = 0; c < 2; ++c) {
      Eigen::VectorXd x(n);
      for (size_t v = 0; v < nv; ++v)
        if (unknown[v] >= 0) x[unknown[v]] = values[v][c];
      const Status status = multigrid_cg(full, multigrid, rhs.col(c), x, options, control, iterations);
      if (!status.is_ok()) return status;
      z.col(c) = x;
    }
    if (stats) {
      stats->nonzeros = static_cast<size_t>(full.nonZeros());
      stats->iterations = iterations;
      stats->levels = multigrid.levels();
    }
  }
  if (!z.allFinite()) return {StatusCode::kInternal, "boundary field: the solve gave non-finite values"};
  for (size_t v = 0; v < nv; ++v)
    if (unknown[v] >= 0) values[v] = z.row(unknown[v]).transpose();
  control.keep_going(Stage::kField, kSteps, kSteps);
  return Status::ok();
}

Status boundary_harmonic_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldSamples& samples,
                               const BoundaryFieldOptions& options, const RunControl& control, DirectionField& out) {
  const size_t nv = mesh.vertices.size();
  const EdgeTopology& topology = adjacency.topology;
  std::vector<Point> sum(nv, Point::Zero());
  std::vector<uint8_t> fixed(nv, 0);
  auto hold_along = [&](Index a, Index b) {
    const Point d = mesh.vertices[b] - mesh.vertices[a];
    if (!(d.squaredNorm() > 0)) return;
    const Point encoded = encode_direction(d.normalized(), options.averaging);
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
  std::vector<Point> values(nv, Point::Zero());
  for (size_t v = 0; v < nv; ++v) {
    const double length = sum[v].norm();
    if (fixed[v] && length > 1e-9) values[v] = sum[v] / length;  // cancelled: held to zero
  }
  sum = {};

  TriangleLocator locator(mesh);
  std::vector<SoftConstraint> soft;
  if (samples.points.size() == samples.directions.size()) {
    for (size_t k = 0; k < samples.points.size(); ++k) {
      const Point& p = samples.points[k];
      const Point& d = samples.directions[k];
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
