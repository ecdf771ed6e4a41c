#include "quadify/cross_field.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "quadify/geometry.hpp"

namespace quadify {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Triplet = Eigen::Triplet<double, int>;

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

// Sorts the columns of rows [first, last) of M, given unsorted and without repeats.
void sort_rows(RowMatrix& M, int first, int last, std::vector<std::pair<int, double>>& row) {
  int* inner = M.innerIndexPtr();
  double* value = M.valuePtr();
  for (int i = first; i < last; ++i) {
    const int begin = M.outerIndexPtr()[i], end = M.outerIndexPtr()[i + 1];
    row.clear();
    for (int k = begin; k < end; ++k) row.emplace_back(inner[k], value[k]);
    std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (int k = begin; k < end; ++k) std::tie(inner[k], value[k]) = row[k - begin];
  }
}

// A row-major matrix from (column, value) entries listed row by row (row i: entries[outer[i] … outer[i+1]),
// in any order, repeats summed); built in place, so no copy of the matrix is made.
RowMatrix from_rows(int rows, int cols, const std::vector<int>& outer, std::vector<std::pair<int, double>>& entries) {
  RowMatrix M(rows, cols);
  M.resizeNonZeros(static_cast<Eigen::Index>(entries.size()));
  int* mo = M.outerIndexPtr();
  int* mi = M.innerIndexPtr();
  double* mv = M.valuePtr();
  int write = 0;
  for (int i = 0; i < rows; ++i) {
    const auto begin = entries.begin() + outer[i], end = entries.begin() + outer[i + 1];
    std::sort(begin, end, [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto it = begin; it != end; ++it) {
      if (write > mo[i] && mi[write - 1] == it->first) {
        mv[write - 1] += it->second;
      } else {
        mi[write] = it->first;
        mv[write++] = it->second;
      }
    }
    mo[i + 1] = write;
  }
  M.resizeNonZeros(write);
  return M;
}

// X·Y, row by row with a dense accumulator (Gustavson): a counting pass, then the products in place.
RowMatrix multiply(const RowMatrix& X, const RowMatrix& Y) {
  const int rows = static_cast<int>(X.rows()), cols = static_cast<int>(Y.cols());
  std::vector<int> slot(static_cast<size_t>(cols), -1);
  RowMatrix M(rows, cols);
  int* mo = M.outerIndexPtr();
  int count = 0;
  for (int i = 0; i < rows; ++i) {
    for (RowMatrix::InnerIterator x(X, i); x; ++x) {
      for (RowMatrix::InnerIterator y(Y, x.col()); y; ++y) {
        if (slot[y.col()] != i) {
          slot[y.col()] = i;
          ++count;
        }
      }
    }
    mo[i + 1] = count;
  }
  M.resizeNonZeros(count);
  int* mi = M.innerIndexPtr();
  double* mv = M.valuePtr();
  std::fill(slot.begin(), slot.end(), -1);
  for (int i = 0; i < rows; ++i) {
    const int start = mo[i];
    int end = start;
    for (RowMatrix::InnerIterator x(X, i); x; ++x) {
      for (RowMatrix::InnerIterator y(Y, x.col()); y; ++y) {
        const int j = static_cast<int>(y.col());
        if (slot[j] < start) {  // not yet in this row (earlier rows' positions are below start)
          slot[j] = end;
          mi[end] = j;
          mv[end++] = x.value() * y.value();
        } else {
          mv[slot[j]] += x.value() * y.value();
        }
      }
    }
  }
  std::vector<std::pair<int, double>> row;
  sort_rows(M, 0, rows, row);
  return M;
}

// Y = A·X (or Y += A·X) for both columns in one pass over A.
void multiply_into(const RowMatrix& A, const Eigen::MatrixX2d& X, Eigen::MatrixX2d& Y, bool add = false) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* a = A.valuePtr();
  const double *x0 = X.data(), *x1 = X.data() + X.rows();
  double *y0 = Y.data(), *y1 = Y.data() + Y.rows();
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    double s0 = 0, s1 = 0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      s0 += a[k] * x0[inner[k]];
      s1 += a[k] * x1[inner[k]];
    }
    y0[i] = add ? y0[i] + s0 : s0;
    y1[i] = add ? y1[i] + s1 : s1;
  }
}

class AggregationMultigrid {
 public:
  // Builds the levels from the full symmetric matrix, which it takes over (A is left empty); false once
  // `control` asks to stop.
  bool build(RowMatrix& A, const RunControl& control) {
    constexpr int kCoarsest = 2000, kMaxLevels = 25;
    levels_.clear();
    levels_.reserve(kMaxLevels);  // Eigen 3.4's sparse matrices copy when moved: levels stay where they are
    for (;;) {
      levels_.emplace_back();
      Level& level = levels_.back();
      level.A.swap(A);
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
      level.b.resize(n, 2);
      level.x.resize(n, 2);
      level.work.resize(n, 2);
      level.omega = 4 / (3 * radius);
      std::vector<int> aggregate;
      const int aggregates = static_cast<int>(levels_.size()) < kMaxLevels && n > kCoarsest
                                 ? aggregate_nodes(level.A, diagonal, aggregate)
                                 : n;
      if (aggregates >= 0.9 * n) {  // small enough, or no longer coarsening: solve it directly
        coarsest_.compute(Eigen::SparseMatrix<double>(level.A));
        return coarsest_.info() == Eigen::Success;
      }
      // P = (I − ω D⁻¹ A)·T, T the piecewise-constant prolongator of the aggregates; coarse A = Pᵀ A P.
      RowMatrix smoother = level.A;  // I − ω D⁻¹ A
      for (int i = 0; i < n; ++i) {
        const double scale = level.omega * level.inverse_diagonal[i];
        for (RowMatrix::InnerIterator it(smoother, i); it; ++it)
          it.valueRef() = (it.col() == i ? 1.0 : 0.0) - scale * it.value();
      }
      RowMatrix tentative(n, aggregates);
      tentative.resizeNonZeros(n);
      for (int i = 0; i < n; ++i) {
        tentative.outerIndexPtr()[i + 1] = i + 1;
        tentative.innerIndexPtr()[i] = aggregate[i];
        tentative.valuePtr()[i] = 1.0;
      }
      RowMatrix P = multiply(smoother, tentative);
      level.P.swap(P);
      level.Pt = level.P.transpose();
      RowMatrix coarse = multiply(level.Pt, multiply(level.A, level.P));
      A.swap(coarse);
      if (control.cancelled && control.cancelled()) return false;
    }
  }

  // z = M⁻¹ r for both columns: one V-cycle from zero. Uses the levels' work arrays, so one call at a time.
  void apply(const Eigen::MatrixX2d& r, Eigen::MatrixX2d& z) {
    levels_[0].b = r;
    cycle(0);
    z = levels_[0].x;
  }
  size_t levels() const { return levels_.size(); }
  const RowMatrix& matrix() const { return levels_[0].A; }

 private:
  struct Level {
    RowMatrix A, P, Pt;  // P: to this level from the next (coarser) one; Pt its transpose
    Eigen::VectorXd inverse_diagonal;
    double omega = 1;             // damping of the prolongator smoothing and of the Jacobi smoother
    Eigen::MatrixX2d b, x, work;  // the cycle's right-hand side, solution and residual (allocated once)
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

  void cycle(size_t l) {
    constexpr int kSweeps = 2;  // damped Jacobi before and after the coarse correction (symmetric)
    Level& level = levels_[l];
    if (l + 1 == levels_.size()) {
      level.x = coarsest_.solve(level.b);
      return;
    }
    auto sweep = [&] {
      multiply_into(level.A, level.x, level.work);
      level.x += level.omega * (level.inverse_diagonal.asDiagonal() * (level.b - level.work));
    };
    level.x = level.omega * (level.inverse_diagonal.asDiagonal() * level.b);
    for (int s = 1; s < kSweeps; ++s) sweep();
    multiply_into(level.A, level.x, level.work);
    level.work = level.b - level.work;
    Level& coarse = levels_[l + 1];
    multiply_into(level.Pt, level.work, coarse.b);
    cycle(l + 1);
    multiply_into(level.P, coarse.x, level.x, true);
    for (int s = 0; s < kSweeps; ++s) sweep();
  }

  std::vector<Level> levels_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarsest_;
};

// Preconditioned conjugate gradients for A X = B, both columns at once (each with its own step lengths), from
// X as given; polls `control` every 16 iterations.
Status multigrid_cg(const RowMatrix& A, AggregationMultigrid& M, const Eigen::MatrixX2d& B, Eigen::MatrixX2d& X,
                    const HarmonicOptions& options, const RunControl& control, int& iterations) {
  const Eigen::Array2d limit = options.tolerance * B.colwise().norm().array().transpose();
  Eigen::MatrixX2d R = B - A * X, Z(X.rows(), 2), P, AP(X.rows(), 2);
  auto active = [&] { return (R.colwise().norm().array().transpose() > limit).eval(); };
  Eigen::Array<bool, 2, 1> going = active();
  if (!going.any()) return Status::ok();
  M.apply(R, Z);
  P = Z;
  Eigen::Array2d rz = R.cwiseProduct(Z).colwise().sum().array().transpose();
  for (int k = 1;; ++k) {
    multiply_into(A, P, AP);
    const Eigen::Array2d pAp = P.cwiseProduct(AP).colwise().sum().array().transpose();
    Eigen::Array2d alpha = Eigen::Array2d::Zero();
    for (int c = 0; c < 2; ++c)
      if (going[c] && pAp[c] > 0) alpha[c] = rz[c] / pAp[c];
    X.noalias() += P * alpha.matrix().asDiagonal();
    R.noalias() -= AP * alpha.matrix().asDiagonal();
    ++iterations;
    going = going && active();
    if (!going.any()) return Status::ok();
    if (iterations >= options.max_iterations || !alpha.allFinite()) {
      return {StatusCode::kInternal, "boundary field: multigrid conjugate gradients did not converge in " +
                                         std::to_string(iterations) + " iterations"};
    }
    if (k % 16 == 0 && control.cancelled && control.cancelled()) return cancelled_status();
    M.apply(R, Z);
    const Eigen::Array2d rz_next = R.cwiseProduct(Z).colwise().sum().array().transpose();
    Eigen::Array2d beta = Eigen::Array2d::Zero();
    for (int c = 0; c < 2; ++c)
      if (going[c] && rz[c] != 0) beta[c] = rz_next[c] / rz[c];
    P = Z + P * beta.matrix().asDiagonal();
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
  weight = {};
  RowMatrix full = from_rows(n, n, outer, entries);  // symmetric, so also its own column-major transpose
  entries = {};
  if (!control.keep_going(Stage::kField, 2, kSteps)) return cancelled_status();

  Eigen::MatrixX2d z(n, 2);
  SparseMatrix A;
  if (options.solver != HarmonicSolver::kMultigrid) A = full;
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
    AggregationMultigrid multigrid;
    if (!multigrid.build(full, control)) return cancelled_status();
    if (!control.keep_going(Stage::kField, 3, kSteps)) return cancelled_status();
    int iterations = 0;
    for (size_t v = 0; v < nv; ++v)
      if (unknown[v] >= 0) z.row(unknown[v]) = values[v].transpose();
    const Status status = multigrid_cg(multigrid.matrix(), multigrid, rhs, z, options, control, iterations);
    if (!status.is_ok()) return status;
    if (stats) {
      stats->nonzeros = static_cast<size_t>(multigrid.matrix().nonZeros());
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
