// Solving A X = B for a sparse symmetric positive definite A and two right-hand sides, by one of four solvers.
#pragma once

#include <cstddef>

#include "quadify/control.hpp"
#include "quadify/numerical/multigrid.hpp"
#include "quadify/numerical/sparse_matrix.hpp"
#include "quadify/status.hpp"

namespace quadify::numerical {

enum class LinearSolver {
  kCholesky,                   // Eigen::SimplicialLDLT with AMD ordering: exact, one factorisation
  kConjugateGradient,          // Eigen::ConjugateGradient, incomplete Cholesky preconditioner, from X as given
  kConjugateGradientDiagonal,  // the same with the diagonal (Jacobi) preconditioner
  kMultigrid,  // CG preconditioned by a smoothed-aggregation algebraic multigrid V-cycle, from X as given
};

struct SolveStats {
  size_t nonzeros = 0;  // of the factor (kCholesky) or of the matrix (iterative solvers)
  int iterations = 0;   // iterative solvers: both columns (kMultigrid solves them together)
  size_t levels = 0;    // kMultigrid
};

// Solves A X = B with A given as its full symmetric matrix (taken over: A is left empty). The iterative solvers
// start from X as given and stop at `limits`. Polls `control.cancelled` between steps and every few iterations.
// Returns ok, kCancelled, or kInternal (with what failed) when the factorisation or the iteration fails or
// gives a value that is not finite.
Status solve_symmetric(SparseRowMatrix& A, const TwoColumns& B, TwoColumns& X, LinearSolver solver,
                       const IterationLimits& limits, const RunControl& control, SolveStats* stats = nullptr);

}  // namespace quadify::numerical
