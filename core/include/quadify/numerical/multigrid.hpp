// Smoothed-aggregation algebraic multigrid (Vaněk, Mandel and Brezina 1996): a V-cycle that preconditions
// conjugate gradients on a symmetric positive definite matrix, two right-hand sides at a time.
#pragma once

#include <Eigen/SparseCholesky>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/numerical/sparse_matrix.hpp"
#include "quadify/status.hpp"

namespace quadify::numerical {

class AggregationMultigrid {
 public:
  // Builds the levels from the full symmetric matrix, which it takes over (A is left empty); false once
  // `control.cancelled` asks to stop, or if the coarsest level cannot be factorised.
  bool build(SparseRowMatrix& A, const RunControl& control);

  // z = M⁻¹ r for both columns: one V-cycle from zero. Uses the levels' work arrays, so one call at a time.
  void apply(const TwoColumns& r, TwoColumns& z);
  size_t levels() const { return levels_.size(); }
  const SparseRowMatrix& matrix() const { return levels_[0].A; }  // the finest level: the matrix taken over

 private:
  struct Level {
    SparseRowMatrix A, P, Pt;  // P: to this level from the next (coarser) one; Pt its transpose
    Eigen::VectorXd inverse_diagonal;
    double omega = 1;       // damping of the prolongator smoothing and of the Jacobi smoother
    TwoColumns b, x, work;  // the cycle's right-hand side, solution and residual (allocated once)
  };

  void cycle(size_t level);

  std::vector<Level> levels_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarsest_;
};

struct IterationLimits {
  double tolerance = 1e-6;      // relative residual, per column
  int max_iterations = 100000;  // both columns together
};

// Preconditioned conjugate gradients for A X = B, both columns at once (each with its own step lengths), from
// X as given; adds the iterations done to `iterations`. Polls `control.cancelled` every 16 iterations.
// Returns ok, kCancelled, or kInternal when it does not converge within the limit.
Status multigrid_cg(const SparseRowMatrix& A, AggregationMultigrid& M, const TwoColumns& B, TwoColumns& X,
                    const IterationLimits& limits, const RunControl& control, int& iterations);

}  // namespace quadify::numerical
