// Convergence estimation on synthetic sequences of known order: every
// expected value below follows from the sequence's definition (e = C x^p,
// phi = phi0 + C x^p), not from running the code.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "harness/convergence.hpp"

namespace sphv::harness {
namespace {

// Non-uniform refinement ratios (1.4, 2, 1.25, 3): an estimator that assumed
// a ratio of 2 would get these wrong.
const std::vector<double> kX = {0.1, 0.1 / 1.4, 0.1 / 2.8, 0.1 / 3.5, 0.1 / 10.5};

std::vector<double> power_law(double C, double p, const std::vector<double>& x) {
  std::vector<double> e;
  for (double v : x) e.push_back(C * std::pow(v, p));
  return e;
}

TEST(PairwiseOrder, RecoversExactOrderWithNonUniformRatios) {
  for (double p : {1.0, 2.0, 0.5, 3.7, -1.0}) {
    const auto e = power_law(3.0, p, kX);
    const auto orders = pairwise_orders(kX, e);
    ASSERT_EQ(orders.size(), kX.size());
    EXPECT_FALSE(orders[0].has_value());
    for (std::size_t k = 1; k < orders.size(); ++k) {
      ASSERT_TRUE(orders[k].has_value());
      EXPECT_NEAR(*orders[k], p, 1e-12) << "level " << k;
    }
  }
}

TEST(PairwiseOrder, UndefinedForZeroOrNonFiniteErrors) {
  EXPECT_FALSE(pairwise_order(0.1, 0.0, 0.05, 1e-3).has_value());
  EXPECT_FALSE(pairwise_order(0.1, 1e-3, 0.05, 0.0).has_value());
  EXPECT_FALSE(pairwise_order(0.1, NAN, 0.05, 1e-3).has_value());
  EXPECT_FALSE(pairwise_order(0.1, 1e-3, 0.1, 1e-4).has_value());
  // Two levels: e halves while x quarters -> order 1/2 exactly.
  EXPECT_NEAR(*pairwise_order(0.4, 2.0, 0.1, 1.0), 0.5, 1e-15);
}

TEST(FitOrder, ExactPowerLawHasUnitR2) {
  const auto e = power_law(7.0, 2.0, kX);
  const auto f = fit_order(kX, e);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->order, 2.0, 1e-12);
  EXPECT_NEAR(f->constant, 7.0, 1e-10);
  EXPECT_NEAR(f->r2, 1.0, 1e-12);
  EXPECT_EQ(f->levels, 5);
}

TEST(FitOrder, LeastSquaresOfTwoPointsIsThePairwiseOrder) {
  // A two-level "fit" must equal the pairwise order; with a perturbed middle
  // point the slope of the symmetric three-point fit is the end-to-end slope
  // (least squares with x spaced evenly in log: the middle point has zero lever).
  const std::vector<double> x = {1.0, 0.5, 0.25};
  std::vector<double> e = {1.0, 0.5, 0.0625};  // middle point off the line e = x^2
  const auto f = fit_order(x, e);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->order, 2.0, 1e-12);
  EXPECT_LT(f->r2, 1.0);
}

TEST(FitOrder, SkipsZeroErrorsAndNeedsTwoLevels) {
  EXPECT_FALSE(fit_order(std::vector<double>{0.1}, std::vector<double>{1.0}).has_value());
  EXPECT_FALSE(
      fit_order(std::vector<double>{0.1, 0.05}, std::vector<double>{0.0, 0.0}).has_value());
  const auto f = fit_order(std::vector<double>{0.1, 0.05, 0.02},
                           std::vector<double>{0.01, 0.0, 0.0004});
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->levels, 2);
  EXPECT_NEAR(f->order, std::log(25.0) / std::log(5.0), 1e-12);
}

TEST(AsymptoticRange, SteadyOrdersAreInRangeAFloorIsNot) {
  const auto steady = pairwise_orders(kX, power_law(1.0, 2.0, kX));
  EXPECT_TRUE(in_asymptotic_range(steady));
  // e = x^2 + floor: the order falls towards zero as the floor is reached.
  std::vector<double> e;
  for (double v : kX) e.push_back(v * v + 1e-4);
  EXPECT_FALSE(in_asymptotic_range(pairwise_orders(kX, e)));
  // Two levels are never enough to judge.
  EXPECT_FALSE(in_asymptotic_range(pairwise_orders(std::vector<double>{0.1, 0.05},
                                                   std::vector<double>{1.0, 0.25})));
}

TEST(Richardson, RecoversOrderLimitAndGciOfAnExactPowerLaw) {
  // phi(x) = phi0 + C x^p on three levels with ratios 1.5 and 2.5.
  const double phi0 = 2.0, C = 0.7, p = 1.8;
  const double x1 = 0.02, x2 = 0.03, x3 = 0.075;
  auto phi = [&](double x) { return phi0 + C * std::pow(x, p); };
  const auto r = richardson(x1, phi(x1), x2, phi(x2), x3, phi(x3));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->order, p, 1e-9);
  EXPECT_NEAR(r->extrapolated, phi0, 1e-12);
  EXPECT_FALSE(r->oscillatory);
  // GCI_fine = Fs |phi1 - phi2| / |phi1| / (r21^p - 1) = Fs C x1^p / phi1 for a power law.
  EXPECT_NEAR(r->gci_fine, kGciSafetyFactor * C * std::pow(x1, p) / phi(x1), 1e-12);
  EXPECT_NEAR(r->rel_error_extrap, C * std::pow(x1, p) / phi0, 1e-12);
}

TEST(Richardson, DetectsOscillatoryConvergence) {
  // phi = 1 + (-1)^k 0.1 x_k: the differences change sign (e21 = -0.003,
  // e32 = 0.006); with r = 2 both times q(p) = 0 and p = ln 2 / ln 2 = 1.
  const auto r = richardson(0.01, 1.001, 0.02, 0.998, 0.04, 1.004);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->oscillatory);
  EXPECT_NEAR(r->order, 1.0, 1e-12);
}

TEST(Richardson, UndefinedWithoutDistinctSolutionsOrWithWrongOrdering) {
  EXPECT_FALSE(richardson(0.01, 1.0, 0.02, 1.0, 0.04, 1.1).has_value());
  EXPECT_FALSE(richardson(0.04, 1.0, 0.02, 1.1, 0.01, 1.2).has_value());  // coarse first
}

}  // namespace
}  // namespace sphv::harness
