// Sparse matrices for the core's linear solves: building, products, and the two-column matrix-vector product.
// Plain linear algebra: no mesh types in numerical/.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <utility>
#include <vector>

namespace quadify::numerical {

using SparseRowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using SparseColumnMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using TwoColumns = Eigen::MatrixX2d;  // two right-hand sides (or unknowns) handled together

// A row-major matrix from (column, value) entries listed row by row (row i: entries[outer[i] … outer[i+1]),
// in any order, repeats summed); built in place, so no copy of the matrix is made. Sorts `entries` per row.
SparseRowMatrix from_rows(int rows, int cols, const std::vector<int>& outer,
                          std::vector<std::pair<int, double>>& entries);

// X·Y, row by row with a dense accumulator (Gustavson); columns sorted in every row.
SparseRowMatrix multiply(const SparseRowMatrix& X, const SparseRowMatrix& Y);

// Y = A·X (or Y += A·X) for both columns in one pass over A.
void multiply_into(const SparseRowMatrix& A, const TwoColumns& X, TwoColumns& Y, bool add = false);

}  // namespace quadify::numerical
