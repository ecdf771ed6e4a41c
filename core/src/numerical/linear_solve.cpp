#include "quadify/numerical/linear_solve.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <string>

namespace quadify::numerical {
namespace {

Status cancelled_status() { return Status::cancelled("cancelled while solving a linear system"); }
bool cancelled(const RunControl& control) { return control.cancelled && control.cancelled(); }

// Eigen's conjugate gradients on both columns from X as given, polling `control` every few hundred iterations.
template <typename Solver>
Status iterate(Solver& cg, const SparseColumnMatrix& A, const TwoColumns& B, TwoColumns& X,
               const IterationLimits& limits, const RunControl& control, SolveStats* stats) {
  cg.compute(A);
  if (cg.info() != Eigen::Success) return {StatusCode::kInternal, "the preconditioner could not be built"};
  if (cancelled(control)) return cancelled_status();
  cg.setTolerance(limits.tolerance);
  constexpr int kChunk = 200;  // iterations between polls (each poll restarts the iteration from its result)
  int total = 0;
  for (int c = 0; c < 2; ++c) {
    Eigen::VectorXd x = X.col(c);
    for (;;) {
      cg.setMaxIterations(std::min(kChunk, std::max(1, limits.max_iterations - total)));
      x = cg.solveWithGuess(B.col(c), x);
      total += static_cast<int>(cg.iterations());
      if (cg.info() == Eigen::Success) break;
      if (total >= limits.max_iterations) {
        return {StatusCode::kInternal,
                "conjugate gradients did not converge in " + std::to_string(limits.max_iterations) + " iterations"};
      }
      if (cancelled(control)) return cancelled_status();
    }
    X.col(c) = x;
  }
  if (stats) {
    stats->nonzeros = static_cast<size_t>(A.nonZeros());
    stats->iterations = total;
  }
  return Status::ok();
}

}  // namespace

Status solve_symmetric(SparseRowMatrix& full, const TwoColumns& B, TwoColumns& X, LinearSolver solver,
                       const IterationLimits& limits, const RunControl& control, SolveStats* stats) {
  if (stats) *stats = SolveStats{};
  SparseColumnMatrix A;
  if (solver != LinearSolver::kMultigrid) {
    A = full;  // symmetric, so its own column-major transpose
    full = {};
  }
  switch (solver) {
    case LinearSolver::kCholesky: {
      Eigen::SimplicialLDLT<SparseColumnMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
      ldlt.analyzePattern(A);
      if (cancelled(control)) return cancelled_status();
      ldlt.factorize(A);
      if (ldlt.info() != Eigen::Success) return {StatusCode::kInternal, "the matrix could not be factorised"};
      if (cancelled(control)) return cancelled_status();
      X = ldlt.solve(B);
      if (stats) stats->nonzeros = static_cast<size_t>(ldlt.matrixL().nestedExpression().nonZeros());
      break;
    }
    case LinearSolver::kConjugateGradient: {
      Eigen::ConjugateGradient<SparseColumnMatrix, Eigen::Lower, Eigen::IncompleteCholesky<double, Eigen::Lower>> cg;
      const Status status = iterate(cg, A, B, X, limits, control, stats);
      if (!status.is_ok()) return status;
      break;
    }
    case LinearSolver::kConjugateGradientDiagonal: {
      Eigen::ConjugateGradient<SparseColumnMatrix, Eigen::Lower, Eigen::DiagonalPreconditioner<double>> cg;
      const Status status = iterate(cg, A, B, X, limits, control, stats);
      if (!status.is_ok()) return status;
      break;
    }
    case LinearSolver::kMultigrid: {
      AggregationMultigrid multigrid;
      if (!multigrid.build(full, control)) {
        return cancelled(control)
                   ? cancelled_status()
                   : Status(StatusCode::kInternal, "the coarsest multigrid level could not be factorised");
      }
      if (cancelled(control)) return cancelled_status();
      int iterations = 0;
      const Status status = multigrid_cg(multigrid.matrix(), multigrid, B, X, limits, control, iterations);
      if (!status.is_ok()) return status;
      if (stats) {
        stats->nonzeros = static_cast<size_t>(multigrid.matrix().nonZeros());
        stats->iterations = iterations;
        stats->levels = multigrid.levels();
      }
      break;
    }
  }
  if (!X.allFinite()) return {StatusCode::kInternal, "the solve gave non-finite values"};
  return Status::ok();
}

}  // namespace quadify::numerical
