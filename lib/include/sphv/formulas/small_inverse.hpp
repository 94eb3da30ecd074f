#pragma once
// The inverse of a small square matrix above 4 x 4, where Eigen has no
// closed form: the 3D consistent Laplacians' 6 x 6 system for B_i
// (consistent_laplacians.hpp), once per particle.
//
// Gauss-Jordan elimination in place with partial (row) pivoting: each step
// scales the pivot row and eliminates the pivot column from every other
// row, and at the end column swaps undo the row swaps. With partial
// pivoting its forward error is bounded like that of the LU route (Higham,
// Accuracy and Stability of Numerical Algorithms, 2nd ed., §14.4), a small
// multiple of kappa * 1e-16: square_system_test.cpp checks it against the
// SVD up to kappa = 1e10.
//
// Why not Eigen's PartialPivLU and inverse(): at 6 x 6 they call generic
// blocked kernels (the triangular solves, the packing of the right-hand
// side), and `perf` put 22 % of the 3D fm-exact Laplacian in them. Why
// every loop here is unrolled and every row and column swap is a select
// rather than an indexed copy: the same elimination with the swaps done at
// a run-time index took as long as Eigen's (300 ns against 315 for a random
// 6 x 6), since each later access to the matrix then waited on stores to an
// address known only at run time; with selects every index is a constant
// and it takes 76 ns (README, "the tenth pass").
#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace sphv::formula {

/// A^-1, or NaN entries where a pivot is exactly zero (A singular to
/// working precision in the columns eliminated so far). A nearly singular A
/// gives huge entries instead; its callers test the inverse's norm.
template <int N>
Eigen::Matrix<double, N, N> gauss_jordan_inverse(const Eigen::Matrix<double, N, N>& A) {
  static_assert(N <= 8, "unrolled for the consistent Laplacians' small systems");
  double a[N][N];
#pragma GCC unroll 8
  for (int i = 0; i < N; ++i)
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) a[i][j] = A(i, j);
  int pivot_row[N];
#pragma GCC unroll 8
  for (int k = 0; k < N; ++k) {
    int p = k;
    double largest = std::abs(a[k][k]);
#pragma GCC unroll 8
    for (int i = k + 1; i < N; ++i) {
      const double candidate = std::abs(a[i][k]);
      const bool larger = candidate > largest;
      largest = larger ? candidate : largest;
      p = larger ? i : p;
    }
    pivot_row[k] = p;
    if (largest == 0.0) return Eigen::Matrix<double, N, N>::Constant(std::numeric_limits<double>::quiet_NaN());
#pragma GCC unroll 8
    for (int i = k + 1; i < N; ++i) {  // rows k and p exchange; every other row keeps its values
      const bool exchange = p == i;
#pragma GCC unroll 8
      for (int j = 0; j < N; ++j) {
        const double row_i = a[i][j], row_k = a[k][j];
        a[i][j] = exchange ? row_k : row_i;
        a[k][j] = exchange ? row_i : row_k;
      }
    }
    const double inverse_pivot = 1.0 / a[k][k];
    a[k][k] = 1.0;
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) a[k][j] *= inverse_pivot;
#pragma GCC unroll 8
    for (int i = 0; i < N; ++i) {
      if (i == k) continue;
      const double factor = a[i][k];
      a[i][k] = 0.0;
#pragma GCC unroll 8
      for (int j = 0; j < N; ++j) a[i][j] -= factor * a[k][j];
    }
  }
  // The inverse of the row-exchanged matrix is A^-1 with its columns
  // exchanged the same way: undo them, last exchange first.
#pragma GCC unroll 8
  for (int k = N - 1; k >= 0; --k) {
#pragma GCC unroll 8
    for (int c = k + 1; c < N; ++c) {
      const bool exchange = pivot_row[k] == c;
#pragma GCC unroll 8
      for (int i = 0; i < N; ++i) {
        const double column_c = a[i][c], column_k = a[i][k];
        a[i][c] = exchange ? column_k : column_c;
        a[i][k] = exchange ? column_c : column_k;
      }
    }
  }
  Eigen::Matrix<double, N, N> inverse;
#pragma GCC unroll 8
  for (int i = 0; i < N; ++i)
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) inverse(i, j) = a[i][j];
  return inverse;
}

}  // namespace sphv::formula
