#pragma once
// Householder QR of the consistent Laplacians' small per-particle systems
// (consistent_laplacians.hpp): A = Q [R; 0] for a tall D^2 x D(D+1)/2 matrix,
// 4 x 3 in 2D and 9 x 6 in 3D.
//
// What fm-exact and fatehi-manzari need from A is the minimum-norm x with
// A^T x = t, and whether A's condition number is within a limit. Both come
// from the QR factors:
//   x = Q [R^-T t; 0]            (Golub & Van Loan, "Matrix Computations",
//                                 4th ed., §5.6.2: the underdetermined
//                                 system A^T x = t by the QR of A; backward
//                                 stable, as the SVD route is);
//   ||A||_F = ||R||_F,  ||A^+||_F = ||R^-1||_F,
// and with n columns sigma_max in [||A||_F / sqrt(n), ||A||_F] and
// sigma_min in [1 / ||A^+||_F, sqrt(n) / ||A^+||_F] (from ||A||_F^2 =
// sum sigma_k^2 and ||A^+||_F^2 = sum sigma_k^-2). The condition test is
// decided by these bounds wherever they decide it, and by the SVD
// (small_svd.hpp) only where they do not (detail::well_conditioned in
// consistent_laplacians.hpp): the QR takes
// about a fifth of the one-sided Jacobi's time at these sizes, whose
// rotations are a chain of dependent square roots and divisions.
#include <Eigen/Core>
#include <cmath>

namespace sphv::formula {

template <int Rows, int Cols>
struct SmallQr {
  static_assert(Rows >= Cols, "the QR of a tall matrix");
  /// Column k: the Householder vector v_k of H_k = I - beta_k v_k v_k^T,
  /// zero above row k. Q = H_0 H_1 ... H_{Cols-1}.
  Eigen::Matrix<double, Rows, Cols> v = Eigen::Matrix<double, Rows, Cols>::Zero();
  Eigen::Matrix<double, Cols, 1> beta = Eigen::Matrix<double, Cols, 1>::Zero();
  Eigen::Matrix<double, Cols, Cols> R = Eigen::Matrix<double, Cols, Cols>::Zero();  ///< upper triangular

  /// The minimum-norm x with A^T x = t (A of full column rank): z = R^-T t
  /// by forward substitution, x = Q [z; 0].
  Eigen::Matrix<double, Rows, 1> min_norm_transposed_solve(const Eigen::Matrix<double, Cols, 1>& t) const {
    Eigen::Matrix<double, Rows, 1> x = Eigen::Matrix<double, Rows, 1>::Zero();
    for (int k = 0; k < Cols; ++k) {
      double s = t[k];
      for (int i = 0; i < k; ++i) s -= R(i, k) * x[i];
      x[k] = s / R(k, k);
    }
    for (int k = Cols - 1; k >= 0; --k) {
      const double w = beta[k] * v.col(k).dot(x);
      x -= w * v.col(k);
    }
    return x;
  }

  /// ||R^-1||_F = ||A^+||_F: infinite or NaN where R is singular.
  double inverse_frobenius() const {
    // Column j of X = R^-1 by back substitution, X upper triangular. Only
    // the condition test reads it, so the reciprocals of the diagonal
    // (Cols divisions, not Cols (Cols + 1) / 2) round it once more: harmless.
    const Eigen::Matrix<double, Cols, 1> inverse_diagonal = R.diagonal().cwiseInverse();
    double sum = 0.0;
    for (int j = 0; j < Cols; ++j) {
      Eigen::Matrix<double, Cols, 1> x = Eigen::Matrix<double, Cols, 1>::Zero();
      x[j] = inverse_diagonal[j];
      for (int i = j - 1; i >= 0; --i) {
        double s = 0.0;
        for (int k = i + 1; k <= j; ++k) s += R(i, k) * x[k];
        x[i] = -s * inverse_diagonal[i];
      }
      sum += x.squaredNorm();
    }
    return std::sqrt(sum);
  }
};

/// A = Q [R; 0] by Householder reflections, the reflection of each column
/// chosen away from its diagonal entry (no cancellation in v_k's first entry).
/// A zero column below the diagonal reflects nothing and leaves R(k, k) = 0.
template <int Rows, int Cols>
SmallQr<Rows, Cols> small_qr(Eigen::Matrix<double, Rows, Cols> A) {
  SmallQr<Rows, Cols> qr;
  for (int k = 0; k < Cols; ++k) {
    double tail = 0.0;
    for (int i = k + 1; i < Rows; ++i) tail += A(i, k) * A(i, k);
    const double head = A(k, k);
    const double norm = std::sqrt(head * head + tail);
    if (norm == 0.0) continue;  // R(k, k) stays 0: A is rank deficient
    const double alpha = head >= 0.0 ? -norm : norm;
    qr.v(k, k) = head - alpha;  // = sign(head) (|head| + norm)
    for (int i = k + 1; i < Rows; ++i) qr.v(i, k) = A(i, k);
    // v^T v = 2 norm (norm + |head|), so beta = 2 / v^T v without forming it.
    qr.beta[k] = 1.0 / (norm * (norm + std::abs(head)));
    qr.R(k, k) = alpha;
    for (int j = k + 1; j < Cols; ++j) {
      double w = 0.0;
      for (int i = k; i < Rows; ++i) w += qr.v(i, k) * A(i, j);
      w *= qr.beta[k];
      for (int i = k; i < Rows; ++i) A(i, j) -= w * qr.v(i, k);
      qr.R(k, j) = A(k, j);
    }
  }
  return qr;
}

}  // namespace sphv::formula
