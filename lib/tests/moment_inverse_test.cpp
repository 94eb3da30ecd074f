// The corrected gradient's 2D moment-matrix inverse from its three distinct
// entries (symmetric_inverse_or_nan, formulas/gradients.hpp) against
// inverse_or_nan<2> of the mirrored matrix: the same bits, including the
// matrices near, at and beyond the closed form's threshold, where both fall
// back to the full-pivoting LU, and non-finite ones. And the 3 x 3 closed
// form written out in scalars (detail::closed_form_inverse_3) against
// Eigen's computeInverseAndDetWithCheck, which it restates: the same bits
// and the same verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "sphv/formulas/gradients.hpp"

namespace sphv::formula {
namespace {

bool same_bits(const Mat<2>& x, const Mat<2>& y) { return std::memcmp(x.data(), y.data(), sizeof(double) * 4) == 0; }

void expect_same_as_general(double a, double b, double d) {
  Mat<2> M;
  M << a, b, b, d;
  const Mat<2> general = inverse_or_nan<2>(M);
  const Mat<2> symmetric = symmetric_inverse_or_nan(a, b, d);
  EXPECT_TRUE(same_bits(general, symmetric)) << "a=" << a << " b=" << b << " d=" << d << "\ngeneral\n"
                                             << general << "\nsymmetric\n"
                                             << symmetric;
}

TEST(MomentInverse, SymmetricTwoByTwoIsTheGeneralInverseBitForBit) {
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0), decade(-12.0, 12.0);
  for (int n = 0; n < 20000; ++n) {
    const double s = std::pow(10.0, decade(rng));  // entries of every size
    expect_same_as_general(s * u(rng), s * u(rng), s * u(rng));
  }
}

TEST(MomentInverse, AgreesAroundTheClosedFormsThresholdAndAtSingularity) {
  // det = a d - b^2 = a d (1 - t) with b^2 = t a d: t from far below 1 to 1
  // and beyond, so |det| / max^2 crosses kClearlyInvertible and reaches 0.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  std::vector<double> ts = {0.0, 0.5, 0.9, 1.0, 1.0 + 1e-12, 2.0};
  for (double e = -16.0; e <= -1.0; e += 0.25) ts.push_back(1.0 - std::pow(10.0, e));
  for (double t : ts)
    for (int n = 0; n < 50; ++n) {
      const double a = u(rng), d = u(rng);
      const double b = std::sqrt(t * a * d);
      expect_same_as_general(a, b, d);
      expect_same_as_general(-a, b, -d);
    }
  expect_same_as_general(0.0, 0.0, 0.0);
  expect_same_as_general(1.0, 1.0, 1.0);
  expect_same_as_general(1.0, 0.0, 0.0);
}

TEST(MomentInverse, AgreesOnNonFiniteEntries) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double x : {nan, inf, -inf}) {
    expect_same_as_general(x, 0.5, 1.0);
    expect_same_as_general(1.0, x, 1.0);
    expect_same_as_general(1.0, 0.5, x);
  }
}

void expect_same_as_eigen_3(const Mat<3>& M, double threshold) {
  Mat<3> eigen_inverse = Mat<3>::Zero(), ours = Mat<3>::Zero();
  double det = 0.0;
  bool eigen_invertible = false;
  M.computeInverseAndDetWithCheck(eigen_inverse, det, eigen_invertible, threshold);
  const bool invertible = detail::closed_form_inverse_3(M, threshold, ours);
  EXPECT_EQ(invertible, eigen_invertible) << M;
  if (invertible && eigen_invertible) {
    EXPECT_EQ(std::memcmp(ours.data(), eigen_inverse.data(), sizeof(double) * 9), 0) << "M\n"
                                                                                      << M << "\nEigen\n"
                                                                                      << eigen_inverse << "\nours\n"
                                                                                      << ours;
  }
}

TEST(MomentInverse, ThreeByThreeClosedFormIsEigensBitForBit) {
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> u(-1.0, 1.0), decade(-12.0, 12.0);
  for (int n = 0; n < 20000; ++n) {
    const double s = std::pow(10.0, decade(rng));
    Mat<3> M;
    for (int k = 0; k < 9; ++k) M.data()[k] = s * u(rng);
    expect_same_as_eigen_3(M, 0.0);
    expect_same_as_eigen_3(M, kClearlyInvertible * s * s * s);
    // A nearly dependent third column: the determinant crosses the threshold.
    Mat<3> N = M;
    N.col(2) = 0.3 * M.col(0) - 2.0 * M.col(1) + std::pow(10.0, -decade(rng) / 2.0 - 6.0) * M.col(2);
    const double scale = N.cwiseAbs().maxCoeff();
    expect_same_as_eigen_3(N, kClearlyInvertible * scale * scale * scale);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Mat<3> with_nan = Mat<3>::Identity();
  with_nan(1, 2) = nan;
  expect_same_as_eigen_3(with_nan, 1e-8);
  expect_same_as_eigen_3(Mat<3>::Zero(), 0.0);
}

}  // namespace
}  // namespace sphv::formula
