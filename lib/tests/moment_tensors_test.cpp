// The consistent Laplacians' moment sums as symmetric tensors
// (formulas/monomials.hpp, consistent_laplacians.hpp): the monomial tables
// against counting and direct products, and the unfolded sums against the
// matrices of docs/method.md §7 summed as written there, pair by pair, from
// gradW, e_ij and y = r_j - r_i (an independent computation of the same
// numbers, in the form the formula is stated in). The corrected gradient's
// moment matrix, summed on and above its diagonal only (gradients.hpp),
// against the same full sum. B_i and u_i from setup_finish (the square
// system in the symmetric basis) against the minimum-norm solution of the
// D^2 x K system by Eigen's SVD.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "sphv/formulas/consistent_laplacians.hpp"
#include "sphv/formulas/evaluate.hpp"
#include "sphv/formulas/gradients.hpp"
#include "sphv/formulas/monomials.hpp"
#include "sphv/layout.hpp"
#include "sphv/neighbors.hpp"
#include "sphv/operators.hpp"

namespace sphv::formula {
namespace {

TEST(Monomials, CountAndOrderAreThoseOfSortedTuples) {
  EXPECT_EQ((Monomials<2, 2>::count), 3);
  EXPECT_EQ((Monomials<2, 3>::count), 4);
  EXPECT_EQ((Monomials<2, 4>::count), 5);
  EXPECT_EQ((Monomials<3, 2>::count), 6);
  EXPECT_EQ((Monomials<3, 3>::count), 10);
  EXPECT_EQ((Monomials<3, 4>::count), 15);
  // Degree 2 is numbered as the quadratics y_c y_d, c <= d.
  int k = 0;
  for (int c = 0; c < 3; ++c)
    for (int d = c; d < 3; ++d, ++k) {
      EXPECT_EQ((Monomials<3, 2>::tuples[static_cast<std::size_t>(k)]), (std::array<int, 2>{c, d}));
      EXPECT_EQ((Monomials<3, 2>::index({d, c})), k);
    }
  for (int n = 0; n < Monomials<3, 4>::count; ++n) {
    auto t = Monomials<3, 4>::tuples[static_cast<std::size_t>(n)];
    EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
    std::reverse(t.begin(), t.end());
    EXPECT_EQ((Monomials<3, 4>::index(t)), n);
  }
}

template <int D>
void raised_monomials_are_products() {
  Eigen::Matrix<double, D, 1> x;
  for (int a = 0; a < D; ++a) x[a] = 1.0 + 0.5 * a;  // exact products in binary
  const auto x2 = raise<D, 2>(x, x);
  const auto x3 = raise<D, 3>(x2, x);
  const auto x4 = raise<D, 4>(x3, x);
  for (int n = 0; n < Monomials<D, 4>::count; ++n) {
    const auto& t = Monomials<D, 4>::tuples[static_cast<std::size_t>(n)];
    EXPECT_EQ(x4[n], x[t[0]] * x[t[1]] * x[t[2]] * x[t[3]]);
  }
  for (int n = 0; n < Monomials<D, 3>::count; ++n) {
    const auto& t = Monomials<D, 3>::tuples[static_cast<std::size_t>(n)];
    EXPECT_EQ(x3[n], x[t[0]] * x[t[1]] * x[t[2]]);
  }
}

TEST(Monomials, RaisedMonomialsAreTheProducts) {
  raised_monomials_are_products<2>();
  raised_monomials_are_products<3>();
}

/// The matrices of docs/method.md §7 for row i, summed as written there.
template <int D>
struct AsWritten {
  static constexpr int K = D * (D + 1) / 2;
  Mat<D> M = Mat<D>::Zero();
  Eigen::Matrix<double, D * D, D> Q = Eigen::Matrix<double, D * D, D>::Zero();
  Eigen::Matrix<double, D * D, K> P = Eigen::Matrix<double, D * D, K>::Zero();
  Eigen::Matrix<double, D, K> s = Eigen::Matrix<double, D, K>::Zero();
  double M_terms = 0.0;
  double Q_terms = 0.0, s_terms = 0.0;  ///< sums of the terms' sizes (P's are M_terms)

  void add(const auto& p) {
    const Vec<D> g = p.gradW();
    const double r = std::sqrt(p.r2);
    const Vec<D> e = p.rij / r;
    const Vec<D> y = -p.rij;
    const double V = p.V_j();
    const Mat<D> T = e * g.transpose();
    const Eigen::Map<const Eigen::Matrix<double, D * D, 1>> vecT(T.data());
    M -= V * g * p.rij.transpose();
    M_terms += V * g.norm() * r;
    Q_terms += V * g.norm();
    s_terms += V * g.norm() * r * r;
    Q += V * vecT * e.transpose();
    int k = 0;
    for (int c = 0; c < D; ++c)
      for (int d = c; d < D; ++d, ++k) {
        P.col(k) -= (V * y[c] * y[d] / r) * vecT;
        s.col(k) += (V * y[c] * y[d]) * g;
      }
  }
};

/// The orthonormal basis of D x D symmetric matrices as columns vec(U_k),
/// numbered like the quadratics y_c y_d (c <= d): E_cc, (E_cd + E_dc)/sqrt 2.
template <int D>
Eigen::Matrix<double, D * D, D*(D + 1) / 2> symmetric_basis() {
  Eigen::Matrix<double, D * D, D*(D + 1) / 2> U = Eigen::Matrix<double, D * D, D*(D + 1) / 2>::Zero();
  for (int k = 0; k < D * (D + 1) / 2; ++k) {
    const auto [c, d] = Monomials<D, 2>::tuples[static_cast<std::size_t>(k)];
    const double w = c == d ? 1.0 : 1.0 / std::sqrt(2.0);
    U(c + D * d, k) += w;
    if (c != d) U(d + D * c, k) += w;
  }
  return U;
}

template <int D>
void unfolded_sums_are_the_matrices(KernelType type) {
  LayoutOptions o;
  o.dx = D == 2 ? 0.05 : 0.125;
  o.jitter = 0.3;
  o.seed = 3;
  const double h = 2.0 * o.dx;
  o.band_width = h;
  const Kernel<D> W(type, h);
  ParticleSet<D> ps = make_layout<D>(Box<D>{}, o, W);
  const NeighborList nl = find_neighbors(ps, h);
  update_density(ps, nl, W);
  const Discretization<D> disc(ps, nl, W);
  const View<D> view = view_of(disc);
  using F = FatehiManzariFamily<D, true>;
  int compared = 0;
  visit_kernel(W, [&](const auto& kernel) {
    using KK = std::decay_t<decltype(kernel)>;
    for (std::size_t i = 0; i < ps.size(); i += 7) {
      const Row<D> row(view, i);
      typename F::Setup st{};
      typename CorrectedGradient<D>::Setup bonet_lok{};
      AsWritten<D> ref;
      for (Index j : nl.row(i)) {
        if (j == i) continue;
        const Pair<D, KK, false> p(row, kernel, j);
        F::setup_pair(st, p);
        CorrectedGradient<D>::setup_pair(bonet_lok, p);
        ref.add(p);
      }
      CorrectedGradient<D>::setup_finish(bonet_lok, row);
      ASSERT_EQ(bonet_lok.M, bonet_lok.M.transpose()) << "i = " << i;
      ASSERT_LE((bonet_lok.M - ref.M).norm(), 1e-13 * ref.M_terms) << "i = " << i;
      const auto u = F::unfold(st);
      // Each sum to round-off of the sum of its terms' sizes: a few
      // products and adds per entry, up to 54 entries (3D P), so 1e-13
      // bounds it; a misplaced index is off by the terms themselves.
      ASSERT_GT(ref.M_terms, 0.0);
      ASSERT_LE((u.M - ref.M).norm(), 1e-13 * ref.M_terms) << "i = " << i;
      // Q and P in the orthonormal basis U of symmetric matrices, built here
      // from its definition: every column of both lies in that space (the
      // premise of the square system), so U^T keeps their norms.
      const Eigen::Matrix<double, D * D, AsWritten<D>::K> U = symmetric_basis<D>();
      ASSERT_LE((ref.Q - U * (U.transpose() * ref.Q)).norm(), 1e-13 * ref.Q_terms) << "i = " << i;
      ASSERT_LE((ref.P - U * (U.transpose() * ref.P)).norm(), 1e-13 * ref.M_terms) << "i = " << i;
      ASSERT_LE((u.Q - U.transpose() * ref.Q).norm(), 1e-13 * ref.Q_terms) << "i = " << i;
      ASSERT_LE((u.P - U.transpose() * ref.P).norm(), 1e-13 * ref.M_terms) << "i = " << i;  // |P's terms| = V |gradW| r
      ASSERT_LE((u.s - ref.s).norm(), 1e-13 * ref.s_terms) << "i = " << i;
      ASSERT_NEAR(st.M_terms, ref.M_terms, 1e-13 * ref.M_terms) << "i = " << i;
      // B_i from setup_finish against the minimum-norm solution of the
      // D^2 x K system as method.md §7 writes it, by Eigen's JacobiSVD: a
      // wrong row scaling or a lost symmetry is off by O(1).
      F::setup_finish(st, row);
      const Mat<D> L = ref.M.inverse();
      const Eigen::Matrix<double, D * D, AsWritten<D>::K> A = 2.0 * ref.P - 2.0 * ref.Q * (L * ref.s);
      Eigen::Matrix<double, AsWritten<D>::K, 1> target;
      for (int k = 0; k < AsWritten<D>::K; ++k) {
        const auto [c, d] = Monomials<D, 2>::tuples[static_cast<std::size_t>(k)];
        target[k] = c == d ? 2.0 : 0.0;
      }
      const Eigen::JacobiSVD<Eigen::Matrix<double, AsWritten<D>::K, D * D>> svd(
          A.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
      const double kappa = svd.singularValues()(0) / svd.singularValues()(AsWritten<D>::K - 1);
      if (!st.defined) {
        ASSERT_GT(kappa, 1e7) << "i = " << i;  // undefined only near or beyond the limit
        continue;
      }
      const Eigen::Matrix<double, D * D, 1> b_ref = svd.solve(target);
      const Eigen::Map<const Eigen::Matrix<double, D * D, 1>> b(st.B.data());
      // Both backward stable: they differ by a small multiple of kappa eps.
      ASSERT_LE((b - b_ref).norm(), 1e-13 * kappa * b_ref.norm()) << "i = " << i << ", kappa " << kappa;
      const Vec<D> u_ref = L.transpose() * (2.0 * ref.Q.transpose() * b_ref);
      ASSERT_LE((st.u - u_ref).norm(), 1e-13 * kappa * (L.norm() * 2.0 * ref.Q.norm() * b_ref.norm()))
          << "i = " << i;
      ++compared;
    }
  });
  EXPECT_GT(compared, 0);
}

TEST(MomentTensors, UnfoldedSumsAreTheMatricesOfMethodMd) {
  for (KernelType k : kAllKernels) {
    SCOPED_TRACE(std::string(kernel_name(k)));
    unfolded_sums_are_the_matrices<2>(k);
    unfolded_sums_are_the_matrices<3>(k);
  }
}

}  // namespace
}  // namespace sphv::formula
