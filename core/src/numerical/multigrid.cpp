#include "quadify/numerical/multigrid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace quadify::numerical {
namespace {

// Standard three-phase aggregation over the strong couplings; returns the number of aggregates.
int aggregate_nodes(const SparseRowMatrix& A, const Eigen::VectorXd& diagonal, std::vector<int>& aggregate) {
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
    for (SparseRowMatrix::InnerIterator it(A, i); it && free; ++it)
      free = !strong(i, static_cast<int>(it.col()), it.value()) || aggregate[it.col()] < 0;
    if (!free) continue;
    aggregate[i] = count;
    for (SparseRowMatrix::InnerIterator it(A, i); it; ++it)
      if (strong(i, static_cast<int>(it.col()), it.value())) aggregate[it.col()] = count;
    ++count;
  }
  const std::vector<int> first = aggregate;
  for (int i = 0; i < n; ++i) {  // 2: the rest join the aggregate of their strongest aggregated neighbour
    if (aggregate[i] >= 0) continue;
    double best = 0;
    for (SparseRowMatrix::InnerIterator it(A, i); it; ++it) {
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
    for (SparseRowMatrix::InnerIterator it(A, i); it; ++it)
      if (aggregate[it.col()] < 0 && strong(i, static_cast<int>(it.col()), it.value())) aggregate[it.col()] = count;
    ++count;
  }
  return count;
}

}  // namespace

bool AggregationMultigrid::build(SparseRowMatrix& A, const RunControl& control) {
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
      for (SparseRowMatrix::InnerIterator it(level.A, i); it; ++it) {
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
    SparseRowMatrix smoother = level.A;  // I − ω D⁻¹ A
    for (int i = 0; i < n; ++i) {
      const double scale = level.omega * level.inverse_diagonal[i];
      for (SparseRowMatrix::InnerIterator it(smoother, i); it; ++it)
        it.valueRef() = (it.col() == i ? 1.0 : 0.0) - scale * it.value();
    }
    SparseRowMatrix tentative(n, aggregates);
    tentative.resizeNonZeros(n);
    for (int i = 0; i < n; ++i) {
      tentative.outerIndexPtr()[i + 1] = i + 1;
      tentative.innerIndexPtr()[i] = aggregate[i];
      tentative.valuePtr()[i] = 1.0;
    }
    SparseRowMatrix P = multiply(smoother, tentative);
    level.P.swap(P);
    level.Pt = level.P.transpose();
    SparseRowMatrix coarse = multiply(level.Pt, multiply(level.A, level.P));
    A.swap(coarse);
    if (control.cancelled && control.cancelled()) return false;
  }
}

void AggregationMultigrid::apply(const TwoColumns& r, TwoColumns& z) {
  levels_[0].b = r;
  cycle(0);
  z = levels_[0].x;
}

void AggregationMultigrid::cycle(size_t l) {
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

Status multigrid_cg(const SparseRowMatrix& A, AggregationMultigrid& M, const TwoColumns& B, TwoColumns& X,
                    const IterationLimits& limits, const RunControl& control, int& iterations) {
  const Eigen::Array2d limit = limits.tolerance * B.colwise().norm().array().transpose();
  TwoColumns R = B - A * X, Z(X.rows(), 2), P, AP(X.rows(), 2);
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
    if (iterations >= limits.max_iterations || !alpha.allFinite()) {
      return {StatusCode::kInternal,
              "multigrid conjugate gradients did not converge in " + std::to_string(iterations) + " iterations"};
    }
    if (k % 16 == 0 && control.cancelled && control.cancelled())
      return Status::cancelled("cancelled while solving a linear system");
    M.apply(R, Z);
    const Eigen::Array2d rz_next = R.cwiseProduct(Z).colwise().sum().array().transpose();
    Eigen::Array2d beta = Eigen::Array2d::Zero();
    for (int c = 0; c < 2; ++c)
      if (going[c] && rz[c] != 0) beta[c] = rz_next[c] / rz[c];
    P = Z + P * beta.matrix().asDiagonal();
    rz = rz_next;
  }
}

}  // namespace quadify::numerical
