// The consistent Laplacians' square per-particle systems
// (consistent_laplacians.hpp), solved through inverse_or_nan (gradients.hpp),
// against Eigen's JacobiSVD, an independent implementation, and the
// condition test decided by norms (conditioning_from_bounds) against the
// same test decided by singular values, on matrices whose singular values
// are chosen.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <optional>
#include <random>

#include "random_matrices.hpp"
#include "sphv/formulas/consistent_laplacians.hpp"
#include "sphv/formulas/gradients.hpp"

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
/// multiple of kappa * 1e-16, as the SVD route's is: the closed form (3 x 3,
/// far from singular) and the LU (6 x 6, and 3 x 3 near singular) alike,
/// up to the condition limit and beyond it.
TEST(SquareSystem, ErrorGrowsLikeTheConditionNumber) {
  std::mt19937 rng(5);
  for (const double kappa : {1e2, 1e4, 1e6, 1e8, 1e10}) {
    for (const bool flat : {false, true}) {
      for (int trial = 0; trial < 20; ++trial) {
        agrees_with_eigen(with_condition<3, 3>(kappa, rng, flat), 100.0 * kappa * 1e-16);
        agrees_with_eigen(with_condition<6, 6>(kappa, rng, flat), 100.0 * kappa * 1e-16);
      }
    }
  }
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
    for (const bool flat : {false, true}) {
      const Eigen::Matrix<double, R, C> A = with_condition<R, C>(kappa, rng, flat);
      const Eigen::JacobiSVD<Eigen::Matrix<double, R, C>> svd(A);
      const double largest = svd.singularValues()[0], smallest = svd.singularValues()[C - 1];
      const double G = inverse_or_nan<C>(A).norm();  // as the formulas compute it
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
  EXPECT_FALSE(detail::well_conditioned(zero, inverse_or_nan<3>(zero).norm(), 0.0));
}

}  // namespace
}  // namespace sphv::formula
