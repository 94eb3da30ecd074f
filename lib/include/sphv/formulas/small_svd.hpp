#pragma once
// The SVD of the consistent Laplacians' small per-particle matrices
// (consistent_laplacians.hpp): M_i (D x D) and the square system for B_i in
// the basis of symmetric matrices, 3 x 3 in 2D and 6 x 6 in 3D. Since 0.2
// the formulas solve for B_i through that system's inverse and call this
// only where norm bounds cannot decide their condition test, within a
// factor of the limit.
//
// One-sided (Hestenes) Jacobi: rotate pairs of columns of A until every pair
// is orthogonal; then A V = U Sigma, the columns' norms are the singular
// values and V is the product of the rotations. It computes every singular
// value, the smallest included, to a small multiple of the unit round-off
// relative to the largest (Demmel & Veselic 1992), as Eigen's JacobiSVD
// does, which sphv used until 0.2 and which took 61 % of fatehi-manzari's
// time at these sizes (its generic two-sided sweeps and QR preconditioner).
#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace sphv::formula {

template <int Rows, int Cols>
struct SmallSvd {
  static_assert(Rows >= Cols, "one-sided Jacobi here orthogonalises the columns of a tall matrix");
  Eigen::Matrix<double, Rows, Cols> AV;  ///< A V = U Sigma: column k is sigma_k u_k
  Eigen::Matrix<double, Cols, Cols> V = Eigen::Matrix<double, Cols, Cols>::Identity();
  Eigen::Matrix<double, Cols, 1> sigma;  ///< unsorted: sigma_k = |column k of AV|
  double largest() const { return sigma.maxCoeff(); }
  double smallest() const { return sigma.minCoeff(); }
};

/// Sweeps until no pair of columns has |a_p . a_q| > sqrt(Rows) eps |a_p| |a_q|
/// (the threshold of LAPACK's dgesvj, Drmac & Veselic 2008: with eps alone
/// round-off can keep a pair rotating; 1 in 10^4 random 4 x 3 matrices then
/// took all kMaxSweeps), at most kMaxSweeps (quadratic convergence: 3-4
/// sweeps and a last one that rotates nothing, at these sizes).
template <int Rows, int Cols>
SmallSvd<Rows, Cols> small_svd(const Eigen::Matrix<double, Rows, Cols>& A) {
  constexpr int kMaxSweeps = 30;
  const double tol = std::sqrt(static_cast<double>(Rows)) * std::numeric_limits<double>::epsilon();
  SmallSvd<Rows, Cols> s;
  s.AV = A;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < Cols - 1; ++p)
      for (int q = p + 1; q < Cols; ++q) {
        const double alpha = s.AV.col(p).squaredNorm(), beta = s.AV.col(q).squaredNorm();
        const double gamma = s.AV.col(p).dot(s.AV.col(q));
        if (!(std::abs(gamma) > tol * std::sqrt(alpha * beta))) continue;
        rotated = true;
        // The rotation that zeroes the (p, q) entry of A^T A (Golub & Van Loan, §8.5).
        const double zeta = (beta - alpha) / (2.0 * gamma);
        const double t = std::copysign(1.0, zeta) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
        const double c = 1.0 / std::sqrt(1.0 + t * t), sn = c * t;
        for (int i = 0; i < Rows; ++i) {
          const double x = s.AV(i, p), y = s.AV(i, q);
          s.AV(i, p) = c * x - sn * y;
          s.AV(i, q) = sn * x + c * y;
        }
        for (int i = 0; i < Cols; ++i) {
          const double x = s.V(i, p), y = s.V(i, q);
          s.V(i, p) = c * x - sn * y;
          s.V(i, q) = sn * x + c * y;
        }
      }
    if (!rotated) break;
  }
  for (int k = 0; k < Cols; ++k) s.sigma[k] = s.AV.col(k).norm();
  return s;
}

}  // namespace sphv::formula
