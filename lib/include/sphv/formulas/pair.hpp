#pragma once
// What a formula descriptor sees (docs/method.md §1, §3): one neighbour pair
// (i, j) with its geometry and kernel values, and the row's own particle i.
//
// A formula descriptor is a class template on the dimension D with static
// members only (see gradients.hpp for the simplest ones):
//
//   name, source            the CLI / CSV name and the thesis acronym or paper
//   Setup                   per-particle tensors at i (NoSetup if none): the
//                           corrected gradient's moment matrix, the difference
//                           Laplacian's grad rho_i, ...
//   setup_pair(s, p)        adds pair p (j != i) to the setup
//   setup_finish(s, row)    optional: e.g. factorise the moment matrix
//   setup_passes            optional (default 1): with n > 1 passes,
//                           setup_pair(s, p, pass) and setup_finish(s, row, pass)
//                           run for pass = 0 .. n-1, each over the whole row
//   coefficient(p) or       a LINEAR formula: row = finish(sum_{j != i}
//   coefficient(s, p)       (f_j - f_i) c_ij). Its weights are finish(c_ij),
//                           so a matrix row is the operator (projection.hpp)
//   term(p, f_i, f_j) or    any other formula: row = finish(sum_j term_ij),
//   term(s, p, f_i, f_j)    the self pair j = i included
//   finish(s, row, sum)     optional (default: the sum itself); linear in the
//                           sum for a linear formula
//   finish_scale(s, row)    or, instead of finish, a number the sum is
//                           multiplied by (DGAF's 1/rho_i)
//   combine(df, c)          optional: how a field difference meets a
//                           coefficient (default df * c for a scalar field,
//                           df . c for a vector field)
//   undefined_for(kernel)   optional: why the formula has no value for a
//                           kernel (its values are then NaN)
//   self_pair_vanishes      optional (default false), for a linear formula:
//                           true promises that the self pair j = i adds
//                           exactly +-0 to the setup and to the coefficient
//                           (every term carries gradW_ii, which is 0 for every
//                           kernel), so the loop need not find i in the row;
//                           or self_pair_vanishes_with<K>, the same for the
//                           KernelOf K only
//
// A pair p offers i, j, rij = r_i - r_j, r2, r(), m_j(), rho_i(), rho_j(),
// V_j(), h() and the kernel's W_ij(), dW_over_r(), gradW(), gradW_over_r()
// (gradW = gradW_over_r r_ij: every kernel is radial), lapW(); a row
// offers i, m_i(), rho_i(), x_i().
//
// evaluate.hpp runs descriptors; formulas.hpp registers them. Whether the
// setup can be accumulated in the same pass as the terms is read off the
// signatures: a coefficient or term that does not take the setup lets the
// loop do both in one pass over the neighbours.
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string_view>

#include "sphv/discretization.hpp"

namespace sphv::formula {

/// The Setup of a formula that needs no per-particle tensors.
struct NoSetup {};

/// The particle data a loop reads: positions, masses, densities and, once a
/// Discretization exists, the volumes V_j = m_j / rho_j (null before, e.g.
/// while densities are being summed). Raw pointers, read once per loop.
template <int D>
struct View {
  View(const ParticleSet<D>& p, const NeighborList& n, const double* volumes = nullptr)
      : ps(p), nl(n), x(p.x.data()), m(p.mass.data()), rho(p.rho.data()), V(volumes) {}

  const ParticleSet<D>& ps;
  const NeighborList& nl;
  const Vec<D>* x;
  const double* m;
  const double* rho;
  const double* V;
};

template <int D>
View<D> view_of(const Discretization<D>& d) {
  return {d.ps, d.nl, d.volumes().data()};
}

/// Particle i, the owner of a row (what setup_finish and finish see). It
/// keeps its own copies of the view's pointers and of r_i, rho_i: values
/// the compiler can hold in registers through the row's loop.
template <int D>
struct Row {
  Row(const View<D>& view, std::size_t i_)
      : v(view), x(view.x), m(view.m), rho(view.rho), V(view.V), i(i_), x_i_(view.x[i_]),
        rho_i_(view.rho[i_]) {}

  const View<D>& v;
  const Vec<D>* x;
  const double* m;
  const double* rho;
  const double* V;
  std::size_t i;

  double m_i() const { return m[i]; }
  double rho_i() const { return rho_i_; }
  const Vec<D>& x_i() const { return x_i_; }

 private:
  Vec<D> x_i_;
  double rho_i_;
};

/// One neighbour pair of row i: r_ij = r_i - r_j (minimum image), r^2, the
/// particles' data and the kernel's values at r_ij. K is a KernelOf
/// (kernel.hpp): r = |r_ij| is computed once, and only if K's shape needs it.
/// Wrap = false promises that the set has no periodic direction (the loops
/// decide it once, so the common case has no branch per pair).
template <int D, class K, bool Wrap = true>
struct Pair {
  static constexpr int dim = D;

  Pair(const Row<D>& row_, const K& kernel, std::size_t j_)
      : row(row_), W(kernel), i(row_.i), j(j_), rij(displacement(row_, j_)), r2(rij.squaredNorm()),
        r_(K::needs_r ? std::sqrt(r2) : 0.0) {}

  static Vec<D> displacement(const Row<D>& row, std::size_t j) {
    Vec<D> d = row.x_i() - row.x[j];
    if constexpr (Wrap)
      if (row.v.ps.has_periodicity()) row.v.ps.wrap(d);
    return d;
  }

  const Row<D>& row;
  const K& W;
  std::size_t i, j;
  Vec<D> rij;  ///< r_i - r_j
  double r2;   ///< |r_ij|^2

  double m_j() const { return row.m[j]; }
  double rho_i() const { return row.rho_i(); }
  double rho_j() const { return row.rho[j]; }
  double V_j() const { return row.V[j]; }  ///< m_j / rho_j
  double h() const { return W.h(); }
  double r() const {
    if constexpr (K::needs_r)
      return r_;
    else
      return std::sqrt(r2);
  }

  double W_ij() const { return W.W(r_, r2); }
  double dW_over_r() const { return W.dW_over_r(r_, r2); }  ///< W'(r) / r
  Vec<D> gradW() const { return W.gradW(rij, r_, r2); }    ///< grad_i W(r_ij), zero at r = 0
  double gradW_over_r() const { return W.gradW_over_r(r_, r2); }  ///< gradW() = gradW_over_r() r_ij
  double lapW() const { return W.lapW(r_, r2); }

 private:
  double r_;
};

/// The pair type descriptors' signatures are read with (whether a formula is
/// linear does not depend on the kernel).
template <int D>
using ProbePair = Pair<D, KernelOf<D, kernel_shape::Poly6>>;

namespace detail {
/// F::self_pair_vanishes_with<K> for the KernelOf (or Kernel) K, else
/// F::self_pair_vanishes; false if F says neither.
template <class F, class K>
constexpr bool self_pair_vanishes() {
  if constexpr (requires { F::template self_pair_vanishes_with<K>; })
    return F::template self_pair_vanishes_with<K>;
  else if constexpr (requires { F::self_pair_vanishes; })
    return F::self_pair_vanishes;
  else
    return false;
}

}  // namespace detail

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace sphv::formula
