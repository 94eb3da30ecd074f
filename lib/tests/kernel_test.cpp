// Kernel tests (method.md §2), each check of kernel_checks.hpp run on every
// kernel in 2D and 3D, and once against a deliberately broken kernel to show
// that it can fail.
#include <gtest/gtest.h>

#include <cmath>

#include "kernel_checks.hpp"

namespace sphv::test {
namespace {

/// Support radii of the tests: not 1, so h-scaling errors show.
constexpr double kH2 = 0.37, kH3 = 1.9;

class KernelCheck : public ::testing::TestWithParam<KernelType> {
 protected:
  RadialKernel<2> k2() const { return radial(Kernel<2>(GetParam(), kH2)); }
  RadialKernel<3> k3() const { return radial(Kernel<3>(GetParam(), kH3)); }
  bool gaussian() const { return GetParam() == KernelType::Gaussian; }
};

TEST_P(KernelCheck, IntegratesToOne) {
  EXPECT_TRUE(integrates_to_one(k2()));
  EXPECT_TRUE(integrates_to_one(k3()));
}

TEST_P(KernelCheck, SupportEdge) {
  if (gaussian()) {
    // The truncated Gaussian is the one kernel that does not vanish at its
    // edge (W(h-) = sigma e^-9 ~ 1.2e-4 sigma): check the documented values.
    EXPECT_TRUE(gaussian_edge_values(k2(), kernel_sigma(GetParam(), 2, kH2)));
    EXPECT_TRUE(gaussian_edge_values(k3(), kernel_sigma(GetParam(), 3, kH3)));
    EXPECT_FALSE(vanishes_at_edge(k2()));
  } else {
    EXPECT_TRUE(vanishes_at_edge(k2()));
    EXPECT_TRUE(vanishes_at_edge(k3()));
  }
}

TEST_P(KernelCheck, FirstDerivativeMatchesFiniteDifferences) {
  EXPECT_TRUE(dW_matches_fd(k2()));
  EXPECT_TRUE(dW_matches_fd(k3()));
}

TEST_P(KernelCheck, SecondDerivativeMatchesFiniteDifferences) {
  EXPECT_TRUE(d2W_matches_fd(k2()));
  EXPECT_TRUE(d2W_matches_fd(k3()));
}

TEST_P(KernelCheck, GradientMatchesFiniteDifferences) {
  EXPECT_TRUE(gradW_matches_fd(k2()));
  EXPECT_TRUE(gradW_matches_fd(k3()));
}

TEST_P(KernelCheck, LaplacianMatchesFiniteDifferences) {
  EXPECT_TRUE(lapW_matches_fd(k2()));
  EXPECT_TRUE(lapW_matches_fd(k3()));
}

TEST_P(KernelCheck, GradientIsOddAndRadial) {
  EXPECT_TRUE(gradW_is_odd_and_radial(k2()));
  EXPECT_TRUE(gradW_is_odd_and_radial(k3()));
}

TEST_P(KernelCheck, DerivativeOverRHasItsLimit) {
  const bool finite = GetParam() != KernelType::Spiky;
  EXPECT_TRUE(dW_over_r_consistent(k2(), finite));
  EXPECT_TRUE(dW_over_r_consistent(k3(), finite));
}

TEST_P(KernelCheck, RadiiCoexistAndScale) {
  EXPECT_TRUE(scales_with_h(radial(Kernel<2>(GetParam(), 1.0)), k2()));
  EXPECT_TRUE(scales_with_h(radial(Kernel<3>(GetParam(), 1.0)), k3()));
}

TEST_P(KernelCheck, NameRoundTrip) {
  EXPECT_EQ(parse_kernel(kernel_name(GetParam())), GetParam());
  EXPECT_FALSE(kernel_description(GetParam()).empty());
}

/// The compile-time kernel the operator loops run (visit_kernel) gives the
/// run-time kernel's numbers, bit for bit, at r2 = r * r: both evaluate the
/// one shape of kernel.hpp, so the checks above hold for the loops too.
template <int D>
::testing::AssertionResult typed_matches_runtime(const Kernel<D>& k) {
  const double h = k.h();
  ::testing::AssertionResult result = ::testing::AssertionSuccess();
  visit_kernel(k, [&](const auto& t) {
    for (int s = 0; s <= 40; ++s) {
      const double r = h * s / 37.0;  // 0, interior points, and beyond h
      const double r2 = r * r;
      if (std::abs(r - h) <= 1e-12 * h) continue;  // at r = h: r against sqrt(r * r), a bit apart
      Vec<D> rij = Vec<D>::Zero();
      rij[0] = 0.6 * r;
      rij[1] = -0.8 * r;
      // The run-time gradW squares sqrt(|r_ij|^2) again; the loops pass |r_ij|^2 itself.
      const double q = std::sqrt(rij.squaredNorm());
      if (t.W(r, r2) != k.W(r) || t.dW_over_r(r, r2) != k.dW_over_r(r) || t.lapW(r, r2) != k.lapW(r) ||
          t.gradW(rij, q, q * q) != k.gradW(rij)) {
        result = ::testing::AssertionFailure()
                 << kernel_name(k.type()) << " " << D << "D at r = " << r << ": W " << t.W(r, r2) << " vs "
                 << k.W(r) << ", W'/r " << t.dW_over_r(r, r2) << " vs " << k.dW_over_r(r) << ", lapW "
                 << t.lapW(r, r2) << " vs " << k.lapW(r);
        return;
      }
    }
  });
  return result;
}

/// The loops test the support on r^2 (no square root): r2 < r2_support must
/// be exactly sqrt(r2) < h, the run-time kernel's test, at the last bit.
TEST(KernelSupport, TestOnRSquaredIsTheTestOnR) {
  for (double h : {0.37, 1.9, 0.1, 2.0 / 19.0, 3.0 / 80.0, 1e-3, 7.0}) {
    const Kernel<2> k(KernelType::Gaussian, h);
    const double t = k.constants().r2_support;
    EXPECT_GE(std::sqrt(t), h) << h;
    EXPECT_LT(std::sqrt(std::nextafter(t, 0.0)), h) << h;
    EXPECT_EQ(k.constants().r2_gradient, std::min(t, h * h));
    // Around the edge, W from r2 (compile-time kernel) and from sqrt(r2) agree on 0.
    visit_kernel(k, [&](const auto& typed) {
      double r2 = std::nextafter(h * h, 0.0);
      for (int step = 0; step < 8; ++step, r2 = std::nextafter(r2, 1e300)) {
        const double r = std::sqrt(r2);
        EXPECT_EQ(typed.W(r, r2) == 0.0, k.W(r) == 0.0) << "h = " << h << ", r2 = " << r2;
      }
    });
  }
}

TEST_P(KernelCheck, CompileTimeKernelIsTheRunTimeKernel) {
  EXPECT_TRUE(typed_matches_runtime(Kernel<2>(GetParam(), kH2)));
  EXPECT_TRUE(typed_matches_runtime(Kernel<3>(GetParam(), kH3)));
}

/// gradW is its factor times r_ij, bit for bit, in both kernel forms, from
/// r = 0 through the support edge and beyond: the consistent Laplacians sum
/// moments of gradW_over_r (consistent_laplacians.hpp) instead of gradW.
template <int D>
::testing::AssertionResult gradient_is_its_factor_times_r(const Kernel<D>& k) {
  const double h = k.h();
  ::testing::AssertionResult result = ::testing::AssertionSuccess();
  visit_kernel(k, [&](const auto& t) {
    for (int s = 0; s <= 400; ++s) {
      Vec<D> rij = Vec<D>::Zero();
      rij[0] = 0.6 * h * s / 370.0;
      rij[D - 1] += -0.8 * h * s / 370.0;
      const double r2 = rij.squaredNorm(), r = std::sqrt(r2);
      if (t.gradW(rij, r, r2) != t.gradW_over_r(r, r2) * rij || k.gradW(rij) != k.gradW_over_r(r, r2) * rij) {
        result = ::testing::AssertionFailure() << kernel_name(k.type()) << " " << D << "D at r = " << r;
        return;
      }
    }
  });
  return result;
}

TEST_P(KernelCheck, GradientIsItsFactorTimesTheDisplacement) {
  EXPECT_TRUE(gradient_is_its_factor_times_r(Kernel<2>(GetParam(), kH2)));
  EXPECT_TRUE(gradient_is_its_factor_times_r(Kernel<3>(GetParam(), kH3)));
}

INSTANTIATE_TEST_SUITE_P(AllKernels, KernelCheck, ::testing::ValuesIn(kAllKernels),
                         [](const auto& info) {
                           std::string n(kernel_name(info.param));
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(KernelPoly6, ClosedFormsOfMethodMd) {
  EXPECT_TRUE(poly6_closed_forms(radial(Kernel<2>(KernelType::Poly6, kH2))));
  EXPECT_TRUE(poly6_closed_forms(radial(Kernel<3>(KernelType::Poly6, kH3))));
}

TEST(KernelPoly6, LaplacianChangesSignAtHOverSqrt3) {
  // method.md §2 pitfall: poly6's lap W vanishes at r = h / sqrt(3) in 2D.
  const Kernel<2> k(KernelType::Poly6, kH2);
  EXPECT_LT(k.lapW(0.99 * kH2 / std::sqrt(3.0)), 0.0);
  EXPECT_GT(k.lapW(1.01 * kH2 / std::sqrt(3.0)), 0.0);
}

TEST(KernelConstruction, RejectsBadRadius) {
  EXPECT_THROW(Kernel<2>(KernelType::Poly6, 0.0), std::invalid_argument);
  EXPECT_THROW(Kernel<3>(KernelType::Cubic, -1.0), std::invalid_argument);
  EXPECT_THROW(Kernel<2>(KernelType::Cubic, std::nan("")), std::invalid_argument);
  EXPECT_THROW(Kernel<2>(KernelType::Cubic, INFINITY), std::invalid_argument);
  EXPECT_FALSE(parse_kernel("poly-6"));
}

// ---- every check against a deliberately broken kernel ------------------
// Each broken kernel is a real kernel with one classic mistake; the check
// aimed at that mistake must report a failure.

template <int D>
RadialKernel<D> good(KernelType t, double h = 0.8) {
  return radial(Kernel<D>(t, h));
}

TEST(KernelBroken, WrongConstantFailsNormalisation) {
  // The quintic 3D constant 3/(359 pi h^3) found in some codes (Monaghan's h
  // = support/3) is 360/359 too large in the support convention: method.md §2.
  auto k = good<3>(KernelType::Quintic);
  auto W = k.W;
  k.W = [W](double r) { return 360.0 / 359.0 * W(r); };
  EXPECT_FALSE(integrates_to_one(k));
  auto k2 = good<2>(KernelType::WendlandC2);
  auto W2 = k2.W;
  k2.W = [W2](double r) { return (1.0 + 1e-8) * W2(r); };  // even a 1e-8 slip shows
  EXPECT_FALSE(integrates_to_one(k2));
}

TEST(KernelBroken, NonVanishingEdgeFailsEdgeCheck) {
  auto k = good<2>(KernelType::Cubic);
  auto W = k.W;
  const double h = k.h, w0 = k.W(0.0);
  k.W = [W, h, w0](double r) { return r < h ? W(r) + 1e-6 * w0 : 0.0; };
  EXPECT_FALSE(vanishes_at_edge(k));
  auto d = good<3>(KernelType::WendlandC4);  // a derivative that misses (1 - q)
  const double sigma = kernel_sigma(KernelType::WendlandC4, 3, d.h);
  d.dW = [sigma, h = d.h](double r) { return r < h ? -sigma / h * (1.0 - r / h) * 1e-3 : 0.0; };
  EXPECT_FALSE(vanishes_at_edge(d));
}

TEST(KernelBroken, WrongGaussianConstantFailsGaussianEdgeCheck) {
  const double h = 0.8;
  auto k = good<2>(KernelType::Gaussian, h);
  auto W = k.W;
  k.W = [W](double r) { return 1.001 * W(r); };
  EXPECT_FALSE(gaussian_edge_values(k, kernel_sigma(KernelType::Gaussian, 2, h)));
  auto u = good<2>(KernelType::Gaussian, h);  // not truncated at r = h
  const double sigma = kernel_sigma(KernelType::Gaussian, 2, h);
  u.W = [sigma, h](double r) { return sigma * std::exp(-9.0 * r * r / (h * h)); };
  EXPECT_FALSE(gaussian_edge_values(u, sigma));
}

TEST(KernelBroken, WrongFirstDerivativeFailsFiniteDifferences) {
  auto k = good<2>(KernelType::Poly6);
  auto dW = k.dW;
  k.dW = [dW](double r) { return 1.01 * dW(r); };
  EXPECT_FALSE(dW_matches_fd(k));
}

TEST(KernelBroken, WrongSecondDerivativeFailsFiniteDifferences) {
  // Quintic's W'' with the third bracket's coefficient 15 typed as 16.
  auto k = good<3>(KernelType::Quintic);
  auto d2W = k.d2W;
  const double h = k.h, s2 = kernel_sigma(KernelType::Quintic, 3, h) / (h * h);
  k.d2W = [d2W, h, s2](double r) {
    const double a = 1.0 - 3.0 * r / h;
    return d2W(r) + (a > 0.0 ? 180.0 * s2 * a * a * a : 0.0);
  };
  EXPECT_FALSE(d2W_matches_fd(k));
}

TEST(KernelBroken, GradientMissingAFactorQFailsFiniteDifferences) {
  // A slip seen in a widely used SPH code (a 3D Wendland gradient lacking a
  // factor q, unnoticed because its tests only checked that gradients sum to
  // zero): finite differences of W must catch it.
  auto k = good<3>(KernelType::WendlandC2);
  auto g = k.gradW;
  const double h = k.h;
  k.gradW = [g, h](const Vec<3>& x) { return Vec<3>(g(x) * h / std::max(x.norm(), 1e-300)); };
  EXPECT_FALSE(gradW_matches_fd(k));
}

TEST(KernelBroken, LaplacianWithWrongDimensionFactorFailsFiniteDifferences) {
  auto k = good<3>(KernelType::Cubic);
  k.lapW = [d2W = k.d2W, dWr = k.dW_over_r](double r) { return d2W(r) + 1.0 * dWr(r); };  // (D-2), not (D-1)
  EXPECT_FALSE(lapW_matches_fd(k));
  auto k2 = good<2>(KernelType::Poly6);
  k2.lapW = [d2W = k2.d2W, dWr = k2.dW_over_r](double r) { return d2W(r) + 2.0 * dWr(r); };  // 3D factor in 2D
  EXPECT_FALSE(lapW_matches_fd(k2));
}

TEST(KernelBroken, AsymmetricGradientFailsSymmetry) {
  auto k = good<2>(KernelType::Spiky);
  auto g = k.gradW;
  k.gradW = [g](const Vec<2>& x) { return Vec<2>(g(x) + Vec<2>(1e-9 * g(x).norm(), 0.0)); };
  EXPECT_FALSE(gradW_is_odd_and_radial(k));
}

TEST(KernelBroken, WrongLimitAtZeroFailsDerivativeOverR) {
  auto k = good<2>(KernelType::Quintic);
  auto f = k.dW_over_r;
  k.dW_over_r = [f](double r) { return r == 0.0 ? 0.0 : f(r); };  // "W'/r = 0 at r = 0"
  EXPECT_FALSE(dW_over_r_consistent(k, true));
}

TEST(KernelBroken, WrongScalingFailsRadiusCheck) {
  auto k = good<3>(KernelType::Cubic, 0.5);
  auto W = k.W;
  k.W = [W](double r) { return 0.5 * 0.5 * W(r) / 0.25; };  // fine: identity
  EXPECT_TRUE(scales_with_h(good<3>(KernelType::Cubic, 1.0), k));
  k.W = [W](double r) { return 0.5 * W(r); };  // h^(D-1) instead of h^D
  EXPECT_FALSE(scales_with_h(good<3>(KernelType::Cubic, 1.0), k));
}

TEST(KernelBroken, Poly6With2DConstantIn3DFailsClosedForms) {
  auto k = good<3>(KernelType::Poly6);
  const double h = k.h, c2 = kernel_sigma(KernelType::Poly6, 2, h) / h;  // 4/(pi h^9)
  k.gradW = [h, c2](const Vec<3>& x) {
    const double a = h * h - x.squaredNorm();
    return Vec<3>(-6.0 * c2 * a * a * x);
  };
  EXPECT_FALSE(poly6_closed_forms(k));
}

}  // namespace
}  // namespace sphv::test
