// The corrected gradient's 2D moment-matrix inverse from its three distinct
// entries (symmetric_inverse_or_nan, formulas/gradients.hpp) against
// inverse_or_nan<2> of the mirrored matrix: the same bits, including the
// matrices near, at and beyond the closed form's threshold, where both fall
// back to the full-pivoting LU, and non-finite ones.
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

}  // namespace
}  // namespace sphv::formula
