#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <utility>
#include <vector>

#include "quadify/numerical/linear_solve.hpp"

namespace quadify::numerical {
namespace {

// The 5-point Laplacian of an m × m grid plus `shift` on the diagonal, from row lists with repeats to be summed.
SparseRowMatrix grid_laplacian(int m, double shift) {
  const int n = m * m;
  std::vector<int> outer(n + 1, 0);
  std::vector<std::pair<int, double>> entries;
  for (int i = 0; i < n; ++i) {
    const int x = i % m, y = i / m;
    entries.push_back({i, shift});
    for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      if (x + dx < 0 || x + dx >= m || y + dy < 0 || y + dy >= m) continue;
      entries.push_back({i, 1.0});  // the diagonal once per neighbour: repeats, summed by from_rows
      entries.push_back({i + dx + m * dy, -1.0});
    }
    outer[i + 1] = static_cast<int>(entries.size());
  }
  return from_rows(n, n, outer, entries);
}

TEST(SparseMatrix, FromRowsSumsRepeatsAndSortsColumns) {
  std::vector<int> outer{0, 3, 4};
  std::vector<std::pair<int, double>> entries{{1, 2.0}, {0, 1.0}, {1, 3.0}, {0, -4.0}};
  const SparseRowMatrix M = from_rows(2, 2, outer, entries);
  EXPECT_EQ(M.nonZeros(), 3);
  EXPECT_EQ(M.coeff(0, 0), 1.0);
  EXPECT_EQ(M.coeff(0, 1), 5.0);
  EXPECT_EQ(M.coeff(1, 0), -4.0);
  EXPECT_EQ(M.coeff(1, 1), 0.0);
}

TEST(SparseMatrix, ProductsAgreeWithDenseArithmetic) {
  const SparseRowMatrix A = grid_laplacian(5, 0.5);
  SparseRowMatrix B = A;
  B.coeffRef(3, 7) = 2.5;  // not symmetric any more
  const Eigen::MatrixXd dense = Eigen::MatrixXd(A) * Eigen::MatrixXd(B);
  const SparseRowMatrix product = multiply(A, B);
  EXPECT_LT((Eigen::MatrixXd(product) - dense).norm(), 1e-12);
  for (int i = 0; i < product.outerSize(); ++i)  // columns sorted within each row
    for (int k = product.outerIndexPtr()[i] + 1; k < product.outerIndexPtr()[i + 1]; ++k)
      ASSERT_LT(product.innerIndexPtr()[k - 1], product.innerIndexPtr()[k]);

  TwoColumns X = TwoColumns::Random(A.cols(), 2), Y(A.rows(), 2);
  multiply_into(A, X, Y);
  EXPECT_LT((Y - Eigen::MatrixXd(A) * X).norm(), 1e-12);
  TwoColumns Z = Y;
  multiply_into(A, X, Z, true);
  EXPECT_LT((Z - 2 * Y).norm(), 1e-12);
}

TEST(LinearSolve, EverySolverMeetsItsResidualOnAGridLaplacian) {
  constexpr int m = 60;  // 3600 unknowns: multigrid builds more than one level (it coarsens above 2000)
  const SparseRowMatrix A = grid_laplacian(m, 1e-3);
  TwoColumns B(m * m, 2);
  for (int i = 0; i < m * m; ++i) B.row(i) << std::sin(0.1 * i), (i % 7) - 3.0;
  for (LinearSolver solver : {LinearSolver::kCholesky, LinearSolver::kConjugateGradient,
                              LinearSolver::kConjugateGradientDiagonal, LinearSolver::kMultigrid}) {
    SparseRowMatrix taken = A;
    TwoColumns X = TwoColumns::Zero(m * m, 2);
    SolveStats stats;
    ASSERT_TRUE(solve_symmetric(taken, B, X, solver, {1e-8, 100000}, {}, &stats).is_ok());
    const double residual = (A * X - B).norm() / B.norm();  // the property itself, not a second solver
    EXPECT_LT(residual, solver == LinearSolver::kCholesky ? 1e-12 : 1e-7) << static_cast<int>(solver);
    if (solver == LinearSolver::kMultigrid) {
      EXPECT_GE(stats.levels, 2u);
    }
    if (solver != LinearSolver::kCholesky) {
      EXPECT_GT(stats.iterations, 0);
    }
  }
}

TEST(LinearSolve, IterativeSolversStopWhenCancelled) {
  const SparseRowMatrix A = grid_laplacian(60, 1e-6);
  const TwoColumns B = TwoColumns::Ones(A.rows(), 2);
  RunControl control;
  control.cancelled = [] { return true; };
  for (LinearSolver solver : {LinearSolver::kCholesky, LinearSolver::kConjugateGradient,
                              LinearSolver::kConjugateGradientDiagonal, LinearSolver::kMultigrid}) {
    SparseRowMatrix taken = A;
    TwoColumns X = TwoColumns::Zero(A.rows(), 2);
    EXPECT_EQ(solve_symmetric(taken, B, X, solver, {1e-12, 100000}, control).code(), StatusCode::kCancelled)
        << static_cast<int>(solver);
  }
}

TEST(LinearSolve, ReportsAnIterationLimitItCannotMeet) {
  SparseRowMatrix A = grid_laplacian(60, 1e-6);
  const TwoColumns B = TwoColumns::Ones(A.rows(), 2);
  TwoColumns X = TwoColumns::Zero(A.rows(), 2);
  const Status status = solve_symmetric(A, B, X, LinearSolver::kConjugateGradientDiagonal, {1e-14, 3}, {});
  EXPECT_EQ(status.code(), StatusCode::kInternal);
  EXPECT_NE(status.message().find("did not converge"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace quadify::numerical
