// SPH operators (docs/method.md §3) tested from mathematics: exactness where the
// formula is exact, symmetry, and the thesis's comparisons of formulas
// (section 2.2.1 of the paper) on the layouts where they can be decided.
#include <gtest/gtest.h>
#include <omp.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "sphv/layout.hpp"
#include "sphv/neighbors.hpp"
#include "sphv/operators.hpp"
#include "sphv/particle_system.hpp"
#include "sphv/thesis_case.hpp"

namespace sphv {
namespace {

/// A particle system ready for operators, and field sampling.
template <int D>
struct Setup {
  Setup(ParticleSet<D> p, KernelType k, double h) : system(std::move(p), k, h) {}
  ParticleSystem<D> system;
  // The parts of `system`, by the names the tests use.
  const ParticleSet<D>& ps = system.particles();
  const Kernel<D>& W = system.kernel();
  const NeighborList& nl = system.neighbors();
  const Discretization<D>& d() const { return system.discretization(); }
  std::vector<double> sample(const std::function<double(const Vec<D>&)>& f) const {
    std::vector<double> v(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) v[i] = f(ps.x[i]);
    return v;
  }
};

template <int D>
Setup<D> lattice(KernelType k, double dx, double h_over_dx, double jitter, bool band,
                 std::uint64_t seed = 1) {
  LayoutOptions o;
  o.dx = dx;
  o.jitter = jitter;
  o.seed = seed;
  o.band_width = band ? h_over_dx * dx : 0.0;
  const double h = h_over_dx * dx;
  return Setup<D>(make_layout<D>(Box<D>{}, o, Kernel<D>(k, h)), k, h);
}

// Random positions with random masses (nothing regular about it).
template <int D>
Setup<D> random_set(KernelType k, std::size_t n, double h, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), m(0.5, 1.5);
  ParticleSet<D> ps;
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> p;
    for (int a = 0; a < D; ++a) p[a] = u(rng);
    ps.add(p, m(rng) / static_cast<double>(n));
  }
  return Setup<D>(std::move(ps), k, h);
}

/// sum_j V_j |grad W_ij| at i: the natural scale of a gradient sum, so that
/// "0 to 1e-12 relative" means relative to the size of the terms that cancel.
template <int D>
double gradient_scale(const Setup<D>& s, std::size_t i) {
  double sc = 0.0;
  for (Index j : s.nl.row(i)) sc += s.ps.mass[j] / s.ps.rho[j] * s.W.gradW(s.ps.displacement(i, j)).norm();
  return sc;
}

constexpr double kRoundoff = 1e-12;  ///< "exact" means zero to this, relative to the scale of the terms

TEST(Operators, DifferenceGradientAndLaplacianOfConstantVanishEverywhere) {
  // f_j - f_i = 0 exactly for f = C, so DGAF, the difference Laplacian and
  // Brookshaw's are 0 on ANY particle set (docs/method.md §3), boundaries included.
  for (KernelType k : kAllKernels) {
    const auto s2 = random_set<2>(k, 500, 0.12, 11);
    const auto s3 = random_set<3>(k, 800, 0.25, 12);
    const auto j2 = lattice<2>(k, 0.05, 2.1, 0.3, true);
    for (double C : {1.0, -7.5, 1e6}) {
      auto check = [&](const auto& s) {
        const auto f = std::vector<double>(s.ps.size(), C);
        const auto g = gradient(GradientFormula::Difference, s.d(), f);
        const auto ld = laplacian(LaplacianFormula::Difference, s.d(), f);
        const auto lb = laplacian(LaplacianFormula::Brookshaw, s.d(), f);
        for (std::size_t i = 0; i < s.ps.size(); ++i) {
          const double scale = std::abs(C) * gradient_scale(s, i) + 1e-300;
          EXPECT_LE(g[i].norm(), kRoundoff * scale) << kernel_name(k) << " i=" << i;
          EXPECT_LE(std::abs(ld[i]), kRoundoff * scale / s.W.h()) << kernel_name(k);
          EXPECT_LE(std::abs(lb[i]), kRoundoff * scale / s.W.h()) << kernel_name(k);
        }
      };
      check(s2);
      check(s3);
      check(j2);
    }
  }
}

TEST(Operators, DifferenceDivergenceOfConstantVectorVanishes) {
  const auto s = random_set<3>(KernelType::Quintic, 700, 0.25, 13);
  const std::vector<Vec<3>> w(s.ps.size(), Vec<3>(1.5, -2.0, 0.25));
  const auto div = divergence(DivergenceFormula::Difference, s.d(), std::span<const Vec<3>>(w));
  for (double v : div) EXPECT_EQ(v, 0.0);
}

TEST(Operators, CorrectedGradientIsExactForLinearFieldsOnJitteredSets) {
  // L_i = (sum_j V_j grad W_ij (x) (r_j - r_i))^-1 makes sum_j V_j (f_j - f_i)
  // grad W_ij map back to the gradient of every linear f (Bonet & Lok 1999).
  for (KernelType k : kAllKernels) {
    const auto s2 = lattice<2>(k, 0.05, 2.1, 0.4, true, 3);
    const Vec<2> a(2.0, -5.0);
    const auto f2 = s2.sample([&](const Vec<2>& x) { return 3.0 + a.dot(x); });
    const auto g2 = gradient(GradientFormula::Corrected, s2.d(), f2);
    for (const auto& g : g2) EXPECT_LE((g - a).norm(), 1e-10 * a.norm()) << kernel_name(k);
    const auto s3 = lattice<3>(k, 0.125, 2.1, 0.4, false, 4);
    const Vec<3> b(0.5, 1.0, -2.0);
    const auto f3 = s3.sample([&](const Vec<3>& x) { return -1.0 + b.dot(x); });
    const auto g3 = gradient(GradientFormula::Corrected, s3.d(), f3);
    for (const auto& g : g3) EXPECT_LE((g - b).norm(), 1e-10 * b.norm()) << kernel_name(k);
  }
}

TEST(Operators, BasicGradientOfConstantVanishesOnInteriorLatticeParticleBySymmetry) {
  // On a regular lattice, an interior particle's neighbours come in pairs
  // +-r with equal volumes, so sum_j V_j C grad W_ij cancels (grad W is odd).
  for (KernelType k : kAllKernels) {
    const auto s = lattice<2>(k, 0.05, 2.6, 0.0, true);
    const auto s3 = lattice<3>(k, 0.1, 2.1, 0.0, true);
    const std::vector<double> f(s.ps.size(), 4.0), f3(s3.ps.size(), 4.0);
    const auto g = gradient(GradientFormula::Basic, s.d(), f);
    const auto g3 = gradient(GradientFormula::Basic, s3.d(), f3);
    for (std::size_t i = 0; i < s.ps.size(); ++i)
      if (in_interior(Box<2>{}, s.ps.x[i], 2 * s.W.h())) {
        EXPECT_LE(g[i].norm(), kRoundoff * 4.0 * gradient_scale(s, i)) << kernel_name(k);
      }
    for (std::size_t i = 0; i < s3.ps.size(); ++i)
      if (in_interior(Box<3>{}, s3.ps.x[i], 2 * s3.W.h())) {
        EXPECT_LE(g3[i].norm(), kRoundoff * 4.0 * gradient_scale(s3, i)) << kernel_name(k);
      }
  }
}

TEST(Operators, DensityOfBandSurroundedLatticeIsRho0) {
  // The band gives every fluid particle the full support of an unbounded
  // lattice (docs/method.md §4), so summation gives rho0 at every fluid particle.
  for (KernelType k : kAllKernels) {
    for (double ratio : {1.5, 2.1, 3.8}) {
      LayoutOptions o;
      o.dx = thesis_case::spacing();
      o.band_width = ratio * o.dx;
      o.rho_ref = 1000.0;
      const Kernel<2> W(k, ratio * o.dx);
      auto ps = make_layout<2>(Box<2>{}, o, W);
      const double rho0 = uniform_lattice_density<2>(Box<2>{}, o, W);
      const auto nl = find_neighbors(ps, W.h());
      update_density(ps, nl, W);
      for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.is_fluid(i)) {
          EXPECT_NEAR(ps.rho[i], rho0, 1e-12 * rho0) << kernel_name(k);
        } else {
          EXPECT_EQ(ps.rho[i], rho0);  // prescribed, not summed
        }
      }
    }
  }
}

TEST(Operators, BasicLaplacianWithSpikyIsNaN) {
  const auto s = lattice<2>(KernelType::Spiky, 0.05, 2.1, 0.0, true);
  const auto f = s.sample([](const Vec<2>& x) { return x.squaredNorm(); });
  const auto lap = laplacian(LaplacianFormula::Basic, s.d(), f);
  for (double v : lap) EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(formula_undefined(LaplacianFormula::Basic, KernelType::Spiky).has_value());
  for (KernelType k : kAllKernels) {
    if (k != KernelType::Spiky) {
      EXPECT_FALSE(formula_undefined(LaplacianFormula::Basic, k).has_value());
    }
  }
  // The other Laplacians skip j = i and stay finite with spiky.
  for (double v : laplacian(LaplacianFormula::Difference, s.d(), f)) EXPECT_TRUE(std::isfinite(v));
}

// Every formula, those whose set-up vector_laplacian keeps for the D
// components included: each component bit for bit the scalar Laplacian's.
TEST(Operators, VectorLaplacianIsComponentwise) {
  const auto s = lattice<3>(KernelType::WendlandC4, 0.125, 2.1, 0.2, true);
  std::vector<Vec<3>> w(s.ps.size());
  std::array<std::vector<double>, 3> c;
  for (auto& ck : c) ck.resize(s.ps.size());
  for (std::size_t i = 0; i < s.ps.size(); ++i) {
    const auto& x = s.ps.x[i];
    w[i] = Vec<3>(x[0] * x[1], std::sin(x[2]), x.squaredNorm());
    for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)][i] = w[i][k];
  }
  for (auto formula : kAllLaplacians) {
    SCOPED_TRACE(std::string(formula_name(formula)));
    const auto vl = vector_laplacian(formula, s.d(), std::span<const Vec<3>>(w));
    for (int k = 0; k < 3; ++k) {
      const auto lk = laplacian(formula, s.d(), c[static_cast<std::size_t>(k)]);
      for (std::size_t i = 0; i < s.ps.size(); ++i)
        ASSERT_EQ(std::memcmp(&vl[i][k], &lk[i], sizeof(double)), 0) << "component " << k << ", i = " << i;
    }
  }
}

TEST(Operators, BasicFormulasAgreeWithHandSumsOnTwoParticles) {
  // Two particles, no symmetry: the sums of docs/method.md §3 written out by hand.
  ParticleSet<2> ps;
  ps.add(Vec<2>(0.0, 0.0), 2.0);
  ps.add(Vec<2>(0.3, 0.4), 3.0);  // r = 0.5
  const Kernel<2> W(KernelType::Poly6, 1.0);
  const auto nl = find_neighbors(ps, 1.0);
  update_density(ps, nl, W);
  const double w0 = W.W(0.0), w1 = W.W(0.5);
  EXPECT_DOUBLE_EQ(ps.rho[0], 2.0 * w0 + 3.0 * w1);
  EXPECT_DOUBLE_EQ(ps.rho[1], 3.0 * w0 + 2.0 * w1);
  const Discretization<2> d(ps, nl, W);
  const std::vector<double> f = {1.5, -2.0};
  const Vec<2> g01 = W.gradW(Vec<2>(-0.3, -0.4));  // grad_0 W(r_0 - r_1)
  const double V1 = 3.0 / ps.rho[1];
  EXPECT_LE((gradient(GradientFormula::Basic, d, f)[0] - V1 * -2.0 * g01).norm(), 1e-15 * g01.norm() * 3);
  EXPECT_LE((gradient(GradientFormula::Difference, d, f)[0] - 3.0 / ps.rho[0] * (-3.5) * g01).norm(),
            1e-14 * g01.norm() * 10);
  const Vec<2> sg = ps.rho[0] * 3.0 * (1.5 / (ps.rho[0] * ps.rho[0]) + -2.0 / (ps.rho[1] * ps.rho[1])) * g01;
  EXPECT_LE((gradient(GradientFormula::Symmetric, d, f)[0] - sg).norm(), 1e-14 * sg.norm());
  const double bl = 2.0 / ps.rho[0] * 1.5 * W.lapW(0.0) + V1 * -2.0 * W.lapW(0.5);
  EXPECT_NEAR(laplacian(LaplacianFormula::Basic, d, f)[0], bl, 1e-14 * std::abs(bl));
  const double br = 2.0 * V1 * 3.5 * Vec<2>(-0.3, -0.4).dot(g01) / (0.25 + kBrookshawEta2);
  EXPECT_NEAR(laplacian(LaplacianFormula::Brookshaw, d, f)[0], br, 1e-14 * std::abs(br));
  const Vec<2> grad_rho0 = 3.0 * g01;
  const double dl = 3.0 / ps.rho[0] * (-3.5) * (W.lapW(0.5) - 2.0 / ps.rho[0] * g01.dot(grad_rho0));
  EXPECT_NEAR(laplacian(LaplacianFormula::Difference, d, f)[0], dl, 1e-14 * std::abs(dl));
}

TEST(Operators, ResultsDoNotDependOnThreadCount) {
  const auto s = random_set<2>(KernelType::Cubic, 6000, 0.03, 14);
  const auto f = s.sample([](const Vec<2>& x) { return std::sin(3 * x[0]) * x[1]; });
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto g1 = gradient(GradientFormula::Corrected, s.d(), f);
  const auto l1 = laplacian(LaplacianFormula::Difference, s.d(), f);
  omp_set_num_threads(std::max(2, saved));
  const auto g2 = gradient(GradientFormula::Corrected, s.d(), f);
  const auto l2 = laplacian(LaplacianFormula::Difference, s.d(), f);
  omp_set_num_threads(saved);
  EXPECT_EQ(g1, g2);
  EXPECT_EQ(l1, l2);
}

TEST(Operators, DiscretizationRefusesMissingDensities) {
  ParticleSet<2> ps;
  ps.add(Vec<2>(0, 0), 1.0);
  const auto nl = find_neighbors(ps, 0.1);
  const Kernel<2> W(KernelType::Poly6, 0.1);
  EXPECT_THROW(Discretization<2>(ps, nl, W), std::invalid_argument);  // rho is NaN until summed
  update_density(ps, nl, W);
  EXPECT_NO_THROW(Discretization<2>(ps, nl, W));
  const NeighborList wrong;
  EXPECT_THROW(Discretization<2>(ps, wrong, W), std::invalid_argument);
}

// ---- the thesis's comparisons (docs/method.md §3, paper section 2.2.1) -------
//
// Layout: the thesis's 19 x 19 cell-centred lattice on [0,1]^2 (dx = 1/19,
// sphv/thesis_case.hpp) with poly6 and h/dx = 2.1, i.e. 12 neighbours besides the particle itself
// in the interior ("about ten", as the thesis used). Errors are taken over
// the fluid particles. Two variants decide the claims:
//   free:     no boundary band (edge particles lack part of their support);
//   jittered: the band of docs/method.md §4 and fluid jittered by 0.1 dx.
// On a REGULAR lattice with the band, BGAF and SGAF of a constant are 0 to
// rounding (every support is full and symmetric) and all three gradients
// coincide for linear fields: the claims cannot be decided there, and the
// test FreeLatticeClaimsNeedIncompleteSupport records it.

constexpr double kThesisHOverDx = 2.1;

struct Errors {
  double max = 0.0, rms = 0.0;
};

// Max and rms over the fluid particles (band particles carry no field
// values of interest and their own supports are cut at the band's edge).
template <class V, class E>
Errors errors(const ParticleSet<2>& ps, const V& approx, const E& exact) {
  Errors e;
  std::size_t n = 0;
  for (std::size_t i = 0; i < approx.size(); ++i) {
    if (!ps.is_fluid(i)) continue;
    const double d = std::abs(static_cast<double>((approx[i] - exact[i]).norm()));
    e.max = std::max(e.max, d);
    e.rms += d * d;
    ++n;
  }
  e.rms = std::sqrt(e.rms / static_cast<double>(n));
  return e;
}

Setup<2> thesis_layout(bool jittered) {
  return lattice<2>(KernelType::Poly6, thesis_case::spacing(), kThesisHOverDx, jittered ? 0.1 : 0.0,
                    jittered, 5);
}

std::array<Errors, 3> gradient_errors(const Setup<2>& s, const std::function<double(const Vec<2>&)>& f,
                                      const std::function<Vec<2>(const Vec<2>&)>& grad) {
  const auto fv = s.sample(f);
  std::vector<Vec<2>> exact(s.ps.size());
  for (std::size_t i = 0; i < s.ps.size(); ++i) exact[i] = grad(s.ps.x[i]);
  return {errors(s.ps, gradient(GradientFormula::Difference, s.d(), fv), exact),
          errors(s.ps, gradient(GradientFormula::Basic, s.d(), fv), exact),
          errors(s.ps, gradient(GradientFormula::Symmetric, s.d(), fv), exact)};
}

// DGAF < BGAF < SGAF in both norms.
::testing::AssertionResult thesis_ordering(const std::array<Errors, 3>& e) {
  const Errors &dg = e[0], &bg = e[1], &sg = e[2];
  if (dg.max < bg.max && bg.max < sg.max && dg.rms < bg.rms && bg.rms < sg.rms)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max/rms errors DGAF " << dg.max << "/" << dg.rms << ", BGAF " << bg.max
                                       << "/" << bg.rms << ", SGAF " << sg.max << "/" << sg.rms;
}

class ThesisClaims : public ::testing::TestWithParam<bool> {};

TEST_P(ThesisClaims, ConstantExactOnlyForDGAFAndErrorGrowsWithC) {
  const auto s = thesis_layout(GetParam());
  std::array<Errors, 3> prev{};
  for (double C : {1.0, 10.0, 100.0}) {
    const auto e = gradient_errors(s, [C](const Vec<2>&) { return C; }, [](const Vec<2>&) { return Vec<2>::Zero(); });
    EXPECT_EQ(e[0].max, 0.0) << "DGAF is exact for constants";
    EXPECT_GT(e[1].max, 1e-3 * C) << "BGAF is not";
    EXPECT_TRUE(thesis_ordering(e)) << "C = " << C;
    if (C > 1.0) {
      // Both errors are C times a fixed sum: they grow linearly in C.
      EXPECT_NEAR(e[1].max / prev[1].max, 10.0, 1e-9);
      EXPECT_NEAR(e[2].max / prev[2].max, 10.0, 1e-9);
    }
    prev = e;
  }
}

TEST_P(ThesisClaims, SameOrderingForLinearField) {
  const auto s = thesis_layout(GetParam());
  EXPECT_TRUE(thesis_ordering(gradient_errors(
      s, [](const Vec<2>& x) { return x[0] + 2 * x[1] + 1; }, [](const Vec<2>&) { return Vec<2>(1.0, 2.0); })));
}

TEST_P(ThesisClaims, SameOrderingForQuadraticField) {
  const auto s = thesis_layout(GetParam());
  constexpr double A = 1.0, B = 2.0, C = 1.0;
  EXPECT_TRUE(thesis_ordering(gradient_errors(
      s, [](const Vec<2>& x) { return A * x[0] * x[0] + B * x[1] * x[1] + C; },
      [](const Vec<2>& x) { return Vec<2>(2 * A * x[0], 2 * B * x[1]); })));
}

TEST_P(ThesisClaims, DifferenceLaplacianBeatsBasicOnXSquaredPlusYSquared) {
  const auto s = thesis_layout(GetParam());
  const auto f = s.sample([](const Vec<2>& x) { return x.squaredNorm(); });
  auto err = [&](LaplacianFormula l) {
    const auto v = laplacian(l, s.d(), f);
    std::vector<Eigen::Matrix<double, 1, 1>> a(v.size()), four(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      a[i](0) = v[i];
      four[i](0) = 4.0;
    }
    return errors(s.ps, a, four);
  };
  const Errors diff = err(LaplacianFormula::Difference), basic = err(LaplacianFormula::Basic);
  EXPECT_LT(diff.max, basic.max);
  EXPECT_LT(diff.rms, basic.rms);
  // By a wide margin: the basic Laplacian's error is of order f / h^2.
  EXPECT_LT(5 * diff.rms, basic.rms) << "difference " << diff.rms << ", basic " << basic.rms;
}

INSTANTIATE_TEST_SUITE_P(Layouts, ThesisClaims, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "jittered_with_band" : "free_lattice"; });

TEST(ThesisClaimsRegularBand, ClaimsNeedIncompleteSupportOrDisorder) {
  // What is true on the regular band-surrounded lattice instead: BGAF and
  // SGAF of a constant are 0 to rounding, and for x + 2y + 1 all three
  // gradients give the same numbers (rho is uniform, so the formulas coincide).
  const auto s = lattice<2>(KernelType::Poly6, thesis_case::spacing(), kThesisHOverDx, 0.0, true);
  const auto e = gradient_errors(s, [](const Vec<2>&) { return 10.0; }, [](const Vec<2>&) { return Vec<2>::Zero(); });
  EXPECT_LE(e[1].max, 1e-11);
  EXPECT_LE(e[2].max, 1e-11);
  const auto l = gradient_errors(
      s, [](const Vec<2>& x) { return x[0] + 2 * x[1] + 1; }, [](const Vec<2>&) { return Vec<2>(1.0, 2.0); });
  EXPECT_NEAR(l[0].max, l[1].max, 1e-10);
  EXPECT_NEAR(l[0].max, l[2].max, 1e-10);
}

}  // namespace
}  // namespace sphv
