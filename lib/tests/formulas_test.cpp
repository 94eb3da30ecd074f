// The formula descriptors and the one loop that runs them (formulas.hpp,
// formulas/evaluate.hpp): the registries, formulas written in this file
// alone and run by the generic machinery (what adding a formula takes),
// per-pair weights and row selections. Expected values come from exact
// identities (linear fields, the operators' own definitions).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <string>

#include "sphv/formulas/evaluate.hpp"
#include "sphv/layout.hpp"
#include "sphv/neighbors.hpp"
#include "sphv/operators.hpp"

namespace sphv {
namespace {

/// A test-only gradient with a two-pass setup: the kernel-weighted least
/// squares fit about the weighted centroid of the neighbours. With
/// omega_j = V_j W_ij, d_j = r_j - r_i, c = sum omega_j d_j / sum omega_j and
/// M = sum omega_j (d_j - c)(d_j - c)^T, grad f_i = sum_j (f_j - f_i) omega_j
/// M^-1 (d_j - c). For f = a . x + b it gives M^-1 [M + sum omega_j (d_j - c)
/// c^T] a = a, exactly, on any set where M is invertible: c must be known
/// before M can be summed, hence two passes.
template <int D>
struct CentredLeastSquaresGradient {
  static constexpr std::string_view name = "test-least-squares", source = "this test";
  struct Setup {
    Vec<D> c = Vec<D>::Zero();
    double weight = 0.0;
    Mat<D> M = Mat<D>::Zero();
    Mat<D> M_inv = Mat<D>::Zero();
  };
  static constexpr int setup_passes = 2;
  static double omega(const auto& p) { return p.V_j() * p.W_ij(); }
  static void setup_pair(Setup& s, const auto& p, int pass) {
    const Vec<D> d = -p.rij;
    if (pass == 0) {
      s.c += omega(p) * d;
      s.weight += omega(p);
    } else {
      s.M += omega(p) * (d - s.c) * (d - s.c).transpose();
    }
  }
  static void setup_finish(Setup& s, const auto& /*row*/, int pass) {
    if (pass == 0)
      s.c /= s.weight;
    else
      s.M_inv = s.M.inverse();
  }
  static Vec<D> coefficient(const Setup& s, const auto& p) { return omega(p) * (s.M_inv * (-p.rij - s.c)); }
};

template <int D>
struct Setup {
  ParticleSet<D> ps;
  Kernel<D> W;
  NeighborList nl;
  Setup(ParticleSet<D> p, KernelType k, double h) : ps(std::move(p)), W(k, h) {
    nl = find_neighbors(ps, h);
    update_density(ps, nl, W);
  }
  Discretization<D> d() const { return {ps, nl, W}; }
};

/// A jittered lattice with the boundary band: every particle has a full,
/// disordered support, so the moment matrices are invertible everywhere.
template <int D>
Setup<D> jittered(KernelType k, double dx, std::uint64_t seed) {
  LayoutOptions o;
  o.dx = dx;
  o.jitter = 0.3;
  o.seed = seed;
  const double h = 2.2 * dx;
  o.band_width = h;
  return Setup<D>(make_layout<D>(Box<D>{}, o, Kernel<D>(k, h)), k, h);
}

template <int D>
std::vector<double> linear_field(const ParticleSet<D>& ps, const Vec<D>& a, double b) {
  std::vector<double> f(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) f[i] = a.dot(ps.x[i]) + b;
  return f;
}

template <int D>
Vec<D> gradient_vector() {
  Vec<D> a;
  for (int k = 0; k < D; ++k) a[k] = 1.5 - 2.0 * k;
  return a;
}

/// "Exact" for a linear field: the error is rounding in sums of ~10-80 terms
/// of size |a| h / dx cancelling to |a|, a few hundred ulps relative.
constexpr double kLinearExact = 1e-10;

TEST(Formulas, ATestOnlyGradientRunsThroughTheGenericLoop) {
  for (KernelType k : kAllKernels) {
    const auto s2 = jittered<2>(k, 0.05, 3);
    const auto s3 = jittered<3>(k, 0.2, 4);
    auto check = [&](const auto& s) {
      constexpr int D = std::remove_cvref_t<decltype(s.ps)>::dim;
      const Vec<D> a = gradient_vector<D>();
      const auto f = linear_field<D>(s.ps, a, 4.0);
      const auto g = formula::evaluate<CentredLeastSquaresGradient<D>>(s.d(), std::span<const double>(f));
      ASSERT_EQ(g.size(), s.ps.size());
      for (std::size_t i = 0; i < g.size(); ++i)
        EXPECT_LE((g[i] - a).norm(), kLinearExact * a.norm()) << kernel_name(k) << " i=" << i;
    };
    check(s2);
    check(s3);
  }
}

TEST(Formulas, TheCorrectedDivergenceMadeOfTheCorrectedGradientIsExactForLinearFields) {
  for (KernelType k : kAllKernels) {
    const auto s = jittered<2>(k, 0.05, 5);
    Mat<2> A;
    A << 0.5, -2.0, 3.0, 1.25;
    std::vector<Vec<2>> w(s.ps.size());
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = A * s.ps.x[i] + Vec<2>(1.0, -1.0);
    const auto div = formula::evaluate<formula::CorrectedDivergence<2>>(s.d(), std::span<const Vec<2>>(w));
    for (double v : div) EXPECT_NEAR(v, A.trace(), kLinearExact * A.norm()) << kernel_name(k);
  }
}

/// sum_j w_ij (f_j - f_i) from for_each_weight, the matrix row times f.
template <class F, int D>
auto weighted_row(const Discretization<D>& d, std::span<const double> f, std::size_t i) {
  using Out = decltype(formula::evaluate_row<F>(formula::view_of(d), d.W, f, i));
  Out sum = formula::detail::zero<Out>(), scale = formula::detail::zero<Out>();
  formula::for_each_weight<F>(formula::view_of(d), d.W, i, [&](std::uint64_t, std::size_t j, const auto& w) {
    sum += w * (f[j] - f[i]);
    if constexpr (std::is_arithmetic_v<Out>)
      scale += std::abs(w * (f[j] - f[i]));
    else
      scale += (w * (f[j] - f[i])).cwiseAbs();
  });
  return std::pair(sum, scale);
}

/// Every registered formula with pair weights, and the test-only one:
/// sum_j w_ij (f_j - f_i) is the operator, to rounding.
TEST(Formulas, WeightsOfEveryLinearFormulaAreItsOperator) {
  const auto s = jittered<2>(KernelType::WendlandC2, 0.05, 6);
  const auto d = s.d();
  std::vector<double> f(s.ps.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = std::sin(3.0 * s.ps.x[i][0]) * std::exp(s.ps.x[i][1]);
  const std::span<const double> fs(f);
  std::size_t formulas = 0;
  auto check = [&]<class F>(const char* what) {
    if constexpr (formula::kLinear<F, formula::Pair<2, Kernel<2>>>) {
      ++formulas;
      const auto op = formula::evaluate<F>(d, fs);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const auto [row, scale] = weighted_row<F>(d, fs, i);
        if constexpr (std::is_arithmetic_v<decltype(row)>)
          EXPECT_NEAR(row, op[i], 1e-12 * scale) << what << " " << F::name << " i=" << i;
        else
          for (int c = 0; c < 2; ++c)
            EXPECT_NEAR(row[c], op[i][c], 1e-12 * scale[c] + 1e-14) << what << " " << F::name << " i=" << i;
      }
    }
  };
  GradientFormulas::for_each<2>([&]<class F, auto>() { check.template operator()<F>("gradient"); });
  LaplacianFormulas::for_each<2>([&]<class F, auto>() { check.template operator()<F>("laplacian"); });
  check.template operator()<CentredLeastSquaresGradient<2>>("test gradient");
  // difference, corrected; difference, brookshaw, fatehi-manzari, fm-exact; the test's
  EXPECT_EQ(formulas, 7u);
}

TEST(Formulas, RegistriesNameEveryFormulaOnce) {
  auto check = [](const auto& all, auto registry) {
    using R = decltype(registry);
    std::set<std::string> names;
    std::size_t k = 0;
    for (auto f : all) {
      EXPECT_EQ(static_cast<std::size_t>(f), k++);
      EXPECT_TRUE(names.insert(std::string(R::name(f))).second) << R::name(f);
      EXPECT_EQ(R::parse(R::name(f)), f);
      EXPECT_FALSE(R::source(f).empty());
    }
    EXPECT_FALSE(R::parse("no-such-formula").has_value());
  };
  check(kAllGradients, GradientFormulas{});
  check(kAllLaplacians, LaplacianFormulas{});
  check(kAllDivergences, DivergenceFormulas{});
  EXPECT_EQ(parse_gradient_formula("corrected"), GradientFormula::Corrected);
  EXPECT_EQ(formula_name(LaplacianFormula::Brookshaw), "brookshaw");
  EXPECT_EQ(formula_source(GradientFormula::Symmetric), "SGAF (thesis)");
  // Pair weights exist exactly for the formulas linear in f_j - f_i.
  EXPECT_FALSE(has_pair_weights(GradientFormula::Basic));
  EXPECT_TRUE(has_pair_weights(GradientFormula::Difference));
  EXPECT_FALSE(has_pair_weights(GradientFormula::Symmetric));
  EXPECT_TRUE(has_pair_weights(GradientFormula::Corrected));
  EXPECT_FALSE(has_pair_weights(LaplacianFormula::Basic));
  EXPECT_TRUE(has_pair_weights(LaplacianFormula::Difference));
  EXPECT_TRUE(has_pair_weights(LaplacianFormula::Brookshaw));
  EXPECT_TRUE(has_pair_weights(LaplacianFormula::FatehiManzari));
  EXPECT_TRUE(has_pair_weights(LaplacianFormula::FmExact));
  EXPECT_EQ(parse_laplacian_formula("fm-exact"), LaplacianFormula::FmExact);
  EXPECT_EQ(parse_divergence_formula("corrected"), DivergenceFormula::Corrected);
}

/// Bit for bit, entry by entry, except that a NaN equals any NaN: which
/// operand's NaN an x86 instruction passes on (its sign, its payload)
/// depends on the operand order GCC chose, which may differ between the
/// two-row loop and the one-row loop.
template <class T>
bool same_bits_or_both_nan(const T& a, const T& b) {
  if constexpr (std::is_arithmetic_v<T>) {
    return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof(T)) == 0;
  } else {
    for (Eigen::Index c = 0; c < a.size(); ++c)
      if (!same_bits_or_both_nan(a[c], b[c])) return false;
    return true;
  }
}

/// evaluate<F> takes the rows two at a time in 2D (evaluate_two_rows) and
/// one at a time in 3D; each row keeps the bits of evaluate_row, the row
/// alone: the same sums in the same order. Every registered formula and the
/// test-only two-pass one, every kernel, 2D and 3D, an odd and an even
/// number of rows, and a selection that pairs each row with another partner
/// (rows of different lengths: the band's edge has fewer neighbours).
template <int D>
void expect_rows_in_pairs_are_rows_alone(KernelType k, std::size_t& compared) {
  const auto s = jittered<D>(k, D == 2 ? 0.1 : 0.25, 9);
  const auto d = s.d();
  const auto v = formula::view_of(d);
  std::vector<double> f(s.ps.size());
  std::vector<Vec<D>> w(s.ps.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i] = std::sin(3.0 * s.ps.x[i][0]) * std::exp(s.ps.x[i][1]);
    for (int c = 0; c < D; ++c) w[i][c] = std::cos(2.0 * s.ps.x[i][(c + 1) % D]) + c;
  }
  std::vector<Index> odd;  // every third particle, backwards: new partners, an odd count
  for (std::size_t i = s.ps.size(); i-- > 0;)
    if (i % 3 == 1) odd.push_back(static_cast<Index>(i));
  if (odd.size() % 2 == 0) odd.pop_back();
  const std::vector<Index> even(odd.begin() + 1, odd.end());
  auto check = [&]<class F, class Value>(std::span<const Value> field) {
    if constexpr (requires { F::undefined_for(KernelType{}); })
      if (F::undefined_for(k)) return;  // evaluate's values are NaN, evaluate_row's undefined
    std::vector<decltype(formula::evaluate<F>(d, field))> results;
    results.push_back(formula::evaluate<F>(d, field));
    results.push_back(formula::evaluate<F>(v, d.W, field, RowSelection(odd)));
    results.push_back(formula::evaluate<F>(v, d.W, field, RowSelection(even)));
    const std::vector<Index>* selections[] = {nullptr, &odd, &even};
    formula::visit_loop(d.ps, d.W, [&]<bool Wrap>(const auto& K) {
      for (std::size_t r = 0; r < results.size(); ++r) {
        const auto& got = results[r];
        for (std::size_t q = 0; q < got.size(); ++q) {
          const std::size_t i = selections[r] ? (*selections[r])[q] : q;
          const auto alone = formula::evaluate_row<F, Wrap>(v, K, field, i);
          ASSERT_TRUE(same_bits_or_both_nan(alone, got[q]))
              << F::name << " " << kernel_name(k) << " D=" << D << " selection " << r << " row " << i;
          ++compared;
        }
      }
    });
  };
  const std::span<const double> fs(f);
  const std::span<const Vec<D>> ws(w);
  GradientFormulas::for_each<D>([&]<class F, auto>() { check.template operator()<F>(fs); });
  LaplacianFormulas::for_each<D>([&]<class F, auto>() { check.template operator()<F>(fs); });
  DivergenceFormulas::for_each<D>([&]<class F, auto>() { check.template operator()<F>(ws); });
  check.template operator()<CentredLeastSquaresGradient<D>>(fs);
}

TEST(Formulas, RowsTakenInPairsHaveTheBitsOfEachRowAlone) {
  std::size_t compared = 0;
  for (KernelType k : kAllKernels) {
    expect_rows_in_pairs_are_rows_alone<2>(k, compared);
    expect_rows_in_pairs_are_rows_alone<3>(k, compared);
  }
  EXPECT_GT(compared, 100000u);  // every formula and kernel ran
}

/// A selection of rows gives those rows of the whole result, bit for bit
/// (each row is reduced alone, in neighbour order).
TEST(Formulas, SelectedRowsAreThoseRowsOfTheWholeResult) {
  const auto s = jittered<2>(KernelType::Cubic, 0.05, 7);
  const auto d = s.d();
  const auto f = linear_field<2>(s.ps, Vec<2>(1.0, 2.0), 0.5);
  std::vector<Vec<2>> w(s.ps.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = Vec<2>(s.ps.x[i][1] * s.ps.x[i][0], -s.ps.x[i][1]);
  std::vector<Index> rows;
  for (std::size_t i = s.ps.size(); i-- > 0;)
    if (i % 7 == 3) rows.push_back(static_cast<Index>(i));
  const RowSelection sel(rows);
  for (auto g : kAllGradients) {
    const auto all = gradient(g, d, f), some = gradient(g, d, f, sel);
    ASSERT_EQ(some.size(), rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(some[k], all[rows[k]]) << formula_name(g);
  }
  for (auto l : kAllLaplacians) {
    const auto all = laplacian(l, d, f), some = laplacian(l, d, f, sel);
    for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(some[k], all[rows[k]]) << formula_name(l);
  }
  for (auto v : kAllDivergences) {
    const auto all = divergence(v, d, std::span<const Vec<2>>(w));
    const auto some = divergence(v, d, std::span<const Vec<2>>(w), sel);
    for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(some[k], all[rows[k]]) << formula_name(v);
  }
  const std::vector<Index> bad = {0, static_cast<Index>(s.ps.size())};
  EXPECT_THROW(gradient(GradientFormula::Basic, d, f, RowSelection(bad)), std::invalid_argument);
}

TEST(Formulas, DiscretizationHoldsTheVolumes) {
  const auto s = jittered<3>(KernelType::Quintic, 0.25, 8);
  const auto d = s.d();
  ASSERT_EQ(d.volumes().size(), s.ps.size());
  for (std::size_t j = 0; j < s.ps.size(); ++j) EXPECT_EQ(d.volume(j), s.ps.mass[j] / s.ps.rho[j]);
}

}  // namespace
}  // namespace sphv
