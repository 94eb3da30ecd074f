// The consistent Laplacians' small SVD (formulas/small_svd.hpp), against
// Eigen's two-sided JacobiSVD, an independent implementation, on the sizes
// it serves (2 x 2, 3 x 3, 4 x 3, 9 x 6) and on matrices built from chosen
// singular values.
#include "sphv/formulas/small_svd.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <random>
#include <vector>

#include "random_matrices.hpp"

namespace sphv::formula {
namespace {

using test_matrices::random_matrix;
using test_matrices::random_orthogonal;

template <int R, int C>
void agrees_with_eigen(const Eigen::Matrix<double, R, C>& A) {
  const auto s = small_svd(A);
  const Eigen::JacobiSVD<Eigen::Matrix<double, R, C>> ref(A);
  std::vector<double> mine(s.sigma.data(), s.sigma.data() + C);
  std::sort(mine.rbegin(), mine.rend());
  const double scale = ref.singularValues()[0];
  for (int k = 0; k < C; ++k) EXPECT_NEAR(mine[static_cast<std::size_t>(k)], ref.singularValues()[k], 1e-14 * scale);
  // V is orthogonal and A V's columns are orthogonal: A = (A V) V^T.
  EXPECT_LE((s.V.transpose() * s.V - Eigen::Matrix<double, C, C>::Identity()).norm(), 1e-14);
  EXPECT_LE((s.AV * s.V.transpose() - A).norm(), 1e-14 * scale);
}

TEST(SmallSvd, AgreesWithEigensJacobiSvdOnRandomMatrices) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 50; ++trial) {
    agrees_with_eigen(random_matrix<2, 2>(rng));
    agrees_with_eigen(random_matrix<3, 3>(rng));
    agrees_with_eigen(random_matrix<4, 3>(rng));
    agrees_with_eigen(random_matrix<9, 6>(rng));
  }
}

/// Singular values chosen over 12 orders of magnitude come back to
/// round-off relative to the largest: the condition test of the consistent
/// Laplacians (1e8) is decided on them.
TEST(SmallSvd, RecoversChosenSingularValuesOverTwelveOrders) {
  std::mt19937 rng(5);
  const Eigen::Vector3d chosen(1.0, 1e-5, 1e-12);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix<double, 4, 3> U = random_orthogonal<4>(rng).leftCols<3>();
    const Eigen::Matrix3d V = random_orthogonal<3>(rng);
    const Eigen::Matrix<double, 4, 3> A = U * chosen.asDiagonal() * V.transpose();
    const auto s = small_svd(A);
    EXPECT_NEAR(s.largest(), 1.0, 1e-15 * 8);
    EXPECT_NEAR(s.smallest(), 1e-12, 1e-15 * 8);
  }
}

/// Dependent columns (collinear neighbours' moments): the smallest singular
/// value is round-off, so the condition number is far above any limit.
TEST(SmallSvd, ARankDeficientMatrixHasARoundOffSmallestValue) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 4, 3> A = random_matrix<4, 3>(rng);
    A.col(2) = 0.3 * A.col(0) - 2.0 * A.col(1);
    const auto s = small_svd(A);
    EXPECT_LE(s.smallest(), 1e-14 * s.largest());
    Eigen::Matrix2d m = random_matrix<2, 2>(rng);
    m.col(1) = -4.0 * m.col(0);
    const auto s2 = small_svd(m);
    EXPECT_LE(s2.smallest(), 1e-14 * s2.largest());
  }
  const auto zero = small_svd(Eigen::Matrix<double, 4, 3>::Zero().eval());
  EXPECT_EQ(zero.largest(), 0.0);
}

}  // namespace
}  // namespace sphv::formula
