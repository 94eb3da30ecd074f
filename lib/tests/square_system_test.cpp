// The consistent Laplacians' square per-particle systems
// (consistent_laplacians.hpp), solved through inverse_or_nan (gradients.hpp),
// against Eigen's JacobiSVD, an independent implementation, and the
// condition test decided by norms (conditioning_from_bounds) against the
// same test decided by singular values, on matrices whose singular values
// are chosen.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>

#include "random_matrices.hpp"
#include "sphv/formulas/consistent_laplacians.hpp"
#include "sphv/formulas/gradients.hpp"
#include "sphv/formulas/small_inverse.hpp"

namespace sphv::formula {
namespace {

using test_matrices::random_matrix;
using test_matrices::random_orthogonal;

/// How the singular values between 1 and 1/kappa are spread.
enum class Spectrum {
  kLogSpaced,  ///< 1 down to 1/kappa, log-spaced
  kFlat,       ///< 1, ..., 1, 1/kappa: the bound F / sqrt(n) on sigma_max is loosest, the SVD decides a wider band
  kLow,        ///< 1, 1/kappa, ..., 1/kappa: the bound 1 / G on sigma_min is loosest (by sqrt(n - 1))
};

/// U diag(sigma) V^T with random orthogonal U, V and sigma from 1 down to
/// 1/kappa, spread as `spectrum` says: a matrix whose condition number is kappa.
template <int R, int C>
Eigen::Matrix<double, R, C> with_condition(double kappa, std::mt19937& rng, Spectrum spectrum = Spectrum::kLogSpaced) {
  Eigen::Matrix<double, C, 1> sigma = Eigen::Matrix<double, C, 1>::Zero();
  for (int k = 0; k < C; ++k) {
    switch (spectrum) {
      case Spectrum::kLogSpaced: sigma[k] = std::pow(kappa, -static_cast<double>(k) / (C - 1)); break;
      case Spectrum::kFlat: sigma[k] = k == C - 1 ? 1.0 / kappa : 1.0; break;
      case Spectrum::kLow: sigma[k] = k == 0 ? 1.0 : 1.0 / kappa; break;
    }
  }
  const Eigen::Matrix<double, R, C> U = random_orthogonal<R>(rng).template leftCols<C>();
  return U * sigma.asDiagonal() * random_orthogonal<C>(rng).transpose();
}

/// The consistent Laplacians' square system A^T beta = t solved as they
/// solve it, through X = inverse_or_nan(A) (beta = X^T t), against Eigen's
/// JacobiSVD, and ||X||_F against sum_k sigma_k^-2.
template <int N>
void agrees_with_eigen(const Eigen::Matrix<double, N, N>& A, double tol) {
  const Eigen::Matrix<double, N, N> X = inverse_or_nan<N>(A);
  std::mt19937 rng(7);
  const Eigen::Matrix<double, N, 1> t = random_matrix<N, 1>(rng);
  const Eigen::JacobiSVD<Eigen::Matrix<double, N, N>> svd(A.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix<double, N, 1> beta_ref = svd.solve(t);
  const Eigen::Matrix<double, N, 1> beta = X.transpose() * t;
  EXPECT_LE((beta - beta_ref).norm(), tol * beta_ref.norm());
  const double expected = std::sqrt(svd.singularValues().cwiseInverse().squaredNorm());
  EXPECT_NEAR(X.norm(), expected, tol * expected);
}

TEST(SquareSystem, AgreesWithEigensJacobiSvdOnRandomMatrices) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 50; ++trial) {
    agrees_with_eigen(random_matrix<3, 3>(rng), 1e-12);
    agrees_with_eigen(random_matrix<6, 6>(rng), 1e-12);
  }
}

/// With condition number kappa the solution's relative error is a small
/// multiple of kappa * 1e-16, as the SVD route's is: the Gauss-Jordan
/// elimination (6 x 6, every spectrum) and the 3 x 3 closed form on the
/// spectra where its determinant stays clear of the threshold (log-spaced,
/// flat), up to the condition limit and beyond it (the LU takes over there).
TEST(SquareSystem, ErrorGrowsLikeTheConditionNumber) {
  std::mt19937 rng(5);
  for (const double kappa : {1e2, 1e4, 1e6, 1e8, 1e10}) {
    for (const Spectrum spectrum : {Spectrum::kLogSpaced, Spectrum::kFlat, Spectrum::kLow}) {
      for (int trial = 0; trial < 20; ++trial) {
        if (spectrum != Spectrum::kLow)
          agrees_with_eigen(with_condition<3, 3>(kappa, rng, spectrum), 100.0 * kappa * 1e-16);
        agrees_with_eigen(with_condition<6, 6>(kappa, rng, spectrum), 100.0 * kappa * 1e-16);
      }
    }
  }
}

/// The 3 x 3 closed form (cofactors over the determinant) is not backward
/// stable: its error follows the rounding of the determinant relative to
/// its value, eps max|A|^3 / |det A|, not eps kappa. With two small singular
/// values (1, 1/kappa, 1/kappa) that ratio is ~kappa^2, and at kappa = 1e4,
/// where |det| sits just above kClearlyInvertible max|A|^3, the error is
/// ~700 kappa eps (6e-10 relative). The threshold caps it: beyond it the
/// full-pivoting LU takes over, so the error stays below ~1e-8 relative, the
/// accuracy kMomentConditionLimit already grants (README, "the tenth pass").
TEST(SquareSystem, ClosedFormErrorFollowsItsDeterminant) {
  std::mt19937 rng(6);
  for (const double kappa : {1e2, 1e3, 1e4, 3e4, 1e5, 1e6, 1e8}) {
    for (const Spectrum spectrum : {Spectrum::kLogSpaced, Spectrum::kFlat, Spectrum::kLow}) {
      for (int trial = 0; trial < 20; ++trial) {
        const Eigen::Matrix<double, 3, 3> A = with_condition<3, 3>(kappa, rng, spectrum);
        const double scale = A.cwiseAbs().maxCoeff();
        const double determinant_ratio = scale * scale * scale / std::abs(A.determinant());
        agrees_with_eigen(A, 100.0 * 1e-16 * std::max(kappa, std::min(determinant_ratio, 1.0 / kClearlyInvertible)));
      }
    }
  }
}

/// A permuted diagonal with a zero in every leading position makes the 6 x 6
/// Gauss-Jordan elimination (small_inverse.hpp) swap rows at every step
/// that has a choice; with powers of two on the diagonal its inverse,
/// D^-1 P^T, is exact in floating point, so it must come out bit for bit.
TEST(SquareSystem, APermutedDiagonalInvertsExactly) {
  const std::array<int, 6> column_of_row = {3, 5, 0, 4, 1, 2};  // no fixed point: A(k, k) = 0
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero(), expected = A;
  for (int r = 0; r < 6; ++r) {
    const int c = column_of_row[static_cast<std::size_t>(r)];
    const double d = std::ldexp(1.0, 3 * r - 7);
    A(r, c) = d;
    expected(c, r) = 1.0 / d;
  }
  EXPECT_EQ(inverse_or_nan<6>(A), expected);
  EXPECT_EQ(gauss_jordan_inverse<6>(A), expected);
}

TEST(SquareSystem, ASingularMatrixHasNoFiniteInverseNorm) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 3, 3> A = random_matrix<3, 3>(rng);
    A.col(2) = 0.3 * A.col(0) - 2.0 * A.col(1);
    Eigen::Matrix<double, 6, 6> B = random_matrix<6, 6>(rng);
    B.col(5) = 0.3 * B.col(0) - 2.0 * B.col(1);
    // Round-off leaves a pivot at ~1e-16 |A| or exactly 0: ||A^-1|| >= 1e14 / |A|.
    EXPECT_FALSE(inverse_or_nan<3>(A).norm() * A.norm() < 1e14);
    EXPECT_FALSE(inverse_or_nan<6>(B).norm() * B.norm() < 1e14);
  }
  EXPECT_FALSE(std::isfinite(inverse_or_nan<3>(Eigen::Matrix<double, 3, 3>::Zero().eval()).norm()));
  EXPECT_FALSE(std::isfinite(inverse_or_nan<6>(Eigen::Matrix<double, 6, 6>::Zero().eval()).norm()));
}

/// The condition test from norms gives the SVD's answer at every condition
/// number, from 1 to 1e12 in steps of 10^0.05 and densely around the limit,
/// with and without a dominant `terms`; and it consults the SVD only within a
/// factor n (1 + 1e-6) of the limit, where the bounds cannot decide (the
/// last 1e-6 in the check: G is the inverse's, with its own rounding).
template <int R, int C>
void bounds_decide_as_the_svd(std::mt19937& rng) {
  std::vector<double> kappas;
  for (int e = 0; e <= 240; ++e) kappas.push_back(std::pow(10.0, 0.05 * e));
  for (int e = -100; e <= 100; ++e) kappas.push_back(kMomentConditionLimit * std::pow(10.0, 0.005 * e));
  int consulted = 0;
  for (const double kappa : kappas) {
    for (const Spectrum spectrum : {Spectrum::kLogSpaced, Spectrum::kFlat, Spectrum::kLow}) {
      const Eigen::Matrix<double, R, C> A = with_condition<R, C>(kappa, rng, spectrum);
      const Eigen::JacobiSVD<Eigen::Matrix<double, R, C>> svd(A);
      const double largest = svd.singularValues()[0], smallest = svd.singularValues()[C - 1];
      const double G2 = inverse_or_nan<C>(A).squaredNorm();  // as the formulas compute it
      for (const double terms : {0.0, 0.5 * largest, 10.0 * largest}) {
        const bool by_svd = detail::well_conditioned(largest, smallest, terms);
        const auto decided = detail::conditioning_from_bounds(A.squaredNorm(), G2, C, terms * terms);
        if (decided) {
          EXPECT_EQ(*decided, by_svd) << "kappa " << kappa;
        }
        const double effective = std::max(largest, terms) / smallest;
        // The formulas' test (the bounds, else small_svd) agrees with Eigen's
        // SVD too, except at the limit itself: there both SVDs have sigma_min
        // only to about kappa * 1e-16 = 1e-8 relative, and rounding decides.
        if (std::abs(effective / kMomentConditionLimit - 1.0) > 1e-6) {
          EXPECT_EQ(detail::well_conditioned(A, G2, terms * terms), by_svd) << "kappa " << kappa;
        }
        if (!decided) {
          ++consulted;
          EXPECT_GE(effective, kMomentConditionLimit / (C * (1.0 + 1e-6)) * (1.0 - 1e-6)) << "kappa " << kappa;
          EXPECT_LE(effective, kMomentConditionLimit * C * (1.0 + 1e-6) * (1.0 + 1e-6)) << "kappa " << kappa;
        }
      }
    }
  }
  EXPECT_GT(consulted, 0);  // the band exists and is exercised
}

TEST(ConditionBounds, DecideAsTheSvdDoesAtEveryConditionNumber) {
  std::mt19937 rng(17);
  bounds_decide_as_the_svd<2, 2>(rng);
  bounds_decide_as_the_svd<3, 3>(rng);
  bounds_decide_as_the_svd<6, 6>(rng);
}

TEST(ConditionBounds, ASingularMatrixIsBeyondTheLimit) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(detail::conditioning_from_bounds(1.0, inf, 3, 0.0), std::optional<bool>(false));
  EXPECT_EQ(detail::conditioning_from_bounds(0.0, inf, 3, 1.0), std::optional<bool>(false));
  // A zero matrix with no terms, or a NaN inverse: the bounds say nothing,
  // and the SVD says no.
  EXPECT_FALSE(detail::conditioning_from_bounds(0.0, inf, 3, 0.0).has_value());
  EXPECT_FALSE(detail::conditioning_from_bounds(1.0, std::nan(""), 3, 0.0).has_value());
  const Eigen::Matrix<double, 3, 3> zero = Eigen::Matrix<double, 3, 3>::Zero();
  EXPECT_FALSE(detail::well_conditioned(zero, inverse_or_nan<3>(zero).squaredNorm(), 0.0));
}

}  // namespace
}  // namespace sphv::formula
