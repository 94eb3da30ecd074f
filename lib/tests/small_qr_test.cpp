// The consistent Laplacians' small QR (formulas/small_qr.hpp) against Eigen's
// JacobiSVD, an independent implementation, and the condition test decided
// by norms (conditioning_from_bounds, consistent_laplacians.hpp) against
// the same test decided by singular values, on matrices whose singular
// values are chosen.
#include "sphv/formulas/small_qr.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <optional>
#include <random>

#include "random_matrices.hpp"
#include "sphv/formulas/consistent_laplacians.hpp"

namespace sphv::formula {
namespace {

using test_matrices::random_matrix;
using test_matrices::random_orthogonal;

/// U diag(sigma) V^T with random orthogonal U, V and sigma from 1 down to
/// 1/kappa, log-spaced: a matrix whose condition number is kappa.
/// With flat = true the spectrum is 1, ..., 1, 1/kappa instead: there the
/// norm bounds are loosest, and the SVD decides a wider band.
template <int R, int C>
Eigen::Matrix<double, R, C> with_condition(double kappa, std::mt19937& rng, bool flat = false) {
  Eigen::Matrix<double, C, 1> sigma;
  for (int k = 0; k < C; ++k)
    sigma[k] = flat ? (k == C - 1 ? 1.0 / kappa : 1.0) : std::pow(kappa, -static_cast<double>(k) / (C - 1));
  const Eigen::Matrix<double, R, C> U = random_orthogonal<R>(rng).template leftCols<C>();
  return U * sigma.asDiagonal() * random_orthogonal<C>(rng).transpose();
}

template <int R, int C>
void agrees_with_eigen(const Eigen::Matrix<double, R, C>& A, double tol) {
  const auto qr = small_qr(A);
  // R is upper triangular and R^T R = A^T A (Q orthogonal).
  EXPECT_EQ(qr.R.template triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm(), 0.0);
  EXPECT_LE((qr.R.transpose() * qr.R - A.transpose() * A).norm(), 1e-14 * A.squaredNorm());
  // The minimum-norm solution of A^T x = t is the pseudo-inverse's.
  std::mt19937 rng(7);
  const Eigen::Matrix<double, C, 1> t = random_matrix<C, 1>(rng);
  const Eigen::JacobiSVD<Eigen::Matrix<double, C, R>> wide(A.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix<double, R, 1> x_ref = wide.solve(t);
  const Eigen::Matrix<double, R, 1> x = qr.min_norm_transposed_solve(t);
  EXPECT_LE((x - x_ref).norm(), tol * x_ref.norm());
  EXPECT_LE((A.transpose() * x - t).norm(), tol * t.norm());
  // ||R^-1||_F^2 = sum_k sigma_k^-2.
  const Eigen::JacobiSVD<Eigen::Matrix<double, R, C>> tall(A);
  const double expected = std::sqrt(tall.singularValues().cwiseInverse().squaredNorm());
  EXPECT_NEAR(qr.inverse_frobenius(), expected, tol * expected);
}

TEST(SmallQr, AgreesWithEigensJacobiSvdOnRandomMatrices) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 50; ++trial) {
    agrees_with_eigen(random_matrix<2, 2>(rng), 1e-12);
    agrees_with_eigen(random_matrix<3, 3>(rng), 1e-12);
    agrees_with_eigen(random_matrix<4, 3>(rng), 1e-12);
    agrees_with_eigen(random_matrix<9, 6>(rng), 1e-12);
  }
}

/// Backward stability: with condition number kappa the solution's relative
/// error is a small multiple of kappa * 1e-16, as the SVD route's is.
TEST(SmallQr, ErrorGrowsLikeTheConditionNumber) {
  std::mt19937 rng(5);
  for (const double kappa : {1e2, 1e4, 1e6, 1e8}) {
    for (int trial = 0; trial < 10; ++trial) {
      agrees_with_eigen(with_condition<4, 3>(kappa, rng), 100.0 * kappa * 1e-16);
      agrees_with_eigen(with_condition<9, 6>(kappa, rng), 100.0 * kappa * 1e-16);
    }
  }
}

TEST(SmallQr, ARankDeficientMatrixHasNoFiniteSmallInverse) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 4, 3> A = random_matrix<4, 3>(rng);
    A.col(2) = 0.3 * A.col(0) - 2.0 * A.col(1);
    // Round-off leaves R(2, 2) at ~1e-16 |A| or exactly 0: ||A^+|| >= 1e14 / |A|.
    EXPECT_FALSE(small_qr(A).inverse_frobenius() * A.norm() < 1e14);
  }
  const auto zero = small_qr(Eigen::Matrix<double, 4, 3>::Zero().eval());
  EXPECT_EQ(zero.R.norm(), 0.0);
  EXPECT_FALSE(std::isfinite(zero.inverse_frobenius()));
}

/// The condition test from norms gives the SVD's answer at every condition
/// number, from 1 to 1e12 in steps of 10^0.05 and densely around the limit,
/// with and without a dominant `terms`; and it consults the SVD only within a
/// factor n (1 + 1e-6) of the limit, where the bounds cannot decide (the
/// last 1e-6 in the check: G is the QR's, with its own rounding).
template <int R, int C>
void bounds_decide_as_the_svd(std::mt19937& rng) {
  std::vector<double> kappas;
  for (int e = 0; e <= 240; ++e) kappas.push_back(std::pow(10.0, 0.05 * e));
  for (int e = -100; e <= 100; ++e) kappas.push_back(kMomentConditionLimit * std::pow(10.0, 0.005 * e));
  int consulted = 0;
  for (const double kappa : kappas) {
    for (const bool flat : {false, true}) {
      const Eigen::Matrix<double, R, C> A = with_condition<R, C>(kappa, rng, flat);
      const Eigen::JacobiSVD<Eigen::Matrix<double, R, C>> svd(A);
      const double largest = svd.singularValues()[0], smallest = svd.singularValues()[C - 1];
      const double G = small_qr(A).inverse_frobenius();  // as the formulas compute it
      for (const double terms : {0.0, 0.5 * largest, 10.0 * largest}) {
        const bool by_svd = detail::well_conditioned(largest, smallest, terms);
        const auto decided = detail::conditioning_from_bounds(A.norm(), G, C, terms);
        if (decided) {
          EXPECT_EQ(*decided, by_svd) << "kappa " << kappa;
        }
        const double effective = std::max(largest, terms) / smallest;
        // The formulas' test (the bounds, else small_svd) agrees with Eigen's
        // SVD too, except at the limit itself: there both SVDs have sigma_min
        // only to about kappa * 1e-16 = 1e-8 relative, and rounding decides.
        if (std::abs(effective / kMomentConditionLimit - 1.0) > 1e-6) {
          EXPECT_EQ(detail::well_conditioned(A, G, terms), by_svd) << "kappa " << kappa;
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
  bounds_decide_as_the_svd<4, 3>(rng);
  bounds_decide_as_the_svd<9, 6>(rng);
}

TEST(ConditionBounds, ASingularMatrixIsBeyondTheLimit) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(detail::conditioning_from_bounds(1.0, inf, 3, 0.0), std::optional<bool>(false));
  EXPECT_EQ(detail::conditioning_from_bounds(0.0, inf, 3, 1.0), std::optional<bool>(false));
  // A zero matrix with no terms, or a NaN inverse: the bounds say nothing,
  // and the SVD says no.
  EXPECT_FALSE(detail::conditioning_from_bounds(0.0, inf, 3, 0.0).has_value());
  EXPECT_FALSE(detail::conditioning_from_bounds(1.0, std::nan(""), 3, 0.0).has_value());
  const Eigen::Matrix<double, 4, 3> zero = Eigen::Matrix<double, 4, 3>::Zero();
  EXPECT_FALSE(detail::well_conditioned(zero, small_qr(zero).inverse_frobenius(), 0.0));
}

}  // namespace
}  // namespace sphv::formula
