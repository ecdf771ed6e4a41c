#include "quadify/numerical/sparse_matrix.hpp"

#include <algorithm>
#include <tuple>

namespace quadify::numerical {
namespace {

// Sorts the columns of rows [first, last) of M, given unsorted and without repeats.
void sort_rows(SparseRowMatrix& M, int first, int last, std::vector<std::pair<int, double>>& row) {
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

}  // namespace

SparseRowMatrix from_rows(int rows, int cols, const std::vector<int>& outer,
                          std::vector<std::pair<int, double>>& entries) {
  SparseRowMatrix M(rows, cols);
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

SparseRowMatrix multiply(const SparseRowMatrix& X, const SparseRowMatrix& Y) {
  const int rows = static_cast<int>(X.rows()), cols = static_cast<int>(Y.cols());
  std::vector<int> slot(static_cast<size_t>(cols), -1);
  SparseRowMatrix M(rows, cols);
  int* mo = M.outerIndexPtr();
  int count = 0;
  for (int i = 0; i < rows; ++i) {
    for (SparseRowMatrix::InnerIterator x(X, i); x; ++x) {
      for (SparseRowMatrix::InnerIterator y(Y, x.col()); y; ++y) {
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
    for (SparseRowMatrix::InnerIterator x(X, i); x; ++x) {
      for (SparseRowMatrix::InnerIterator y(Y, x.col()); y; ++y) {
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

void multiply_into(const SparseRowMatrix& A, const TwoColumns& X, TwoColumns& Y, bool add) {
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

}  // namespace quadify::numerical
