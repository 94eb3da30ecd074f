#pragma once
// Random test matrices for the small per-particle factorisations
// (small_svd_test.cpp, square_system_test.cpp): entries uniform in [-1, 1], and
// random orthogonal matrices to build matrices of chosen singular values.
#include <Eigen/Core>
#include <Eigen/QR>
#include <random>

namespace sphv::formula::test_matrices {

template <int R, int C>
Eigen::Matrix<double, R, C> random_matrix(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, R, C> m;
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) m(i, j) = u(rng);
  return m;
}

/// A random orthogonal matrix (Q of a random matrix's QR).
template <int N>
Eigen::Matrix<double, N, N> random_orthogonal(std::mt19937& rng) {
  return Eigen::HouseholderQR<Eigen::Matrix<double, N, N>>(random_matrix<N, N>(rng)).householderQ();
}

}  // namespace sphv::formula::test_matrices
