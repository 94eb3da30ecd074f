#pragma once
// The one loop that runs every formula descriptor (pair.hpp) over neighbour
// rows, and the weights of a linear formula's row (what the projection
// matrix is made of, projection.hpp). Rows are independent: each is reduced
// by one thread in neighbour order, so results do not depend on the thread
// count, and nothing is allocated per pair.
#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sphv/formulas/pair.hpp"

namespace sphv::formula {

namespace detail {

/// An Eigen expression evaluated into its plain matrix type; a number as is.
template <class T>
auto plain(const T& x) {
  if constexpr (requires { typename T::PlainObject; })
    return typename T::PlainObject(x);
  else
    return x;
}

template <class T>
T zero() {
  if constexpr (requires { T::Zero(); })
    return T::Zero();
  else
    return T{};
}

template <class T>
T not_a_number() {
  if constexpr (requires { T::Constant(kNaN); })
    return T::Constant(kNaN);
  else
    return T(kNaN);
}

template <class F>
constexpr int setup_passes() {
  if constexpr (requires { F::setup_passes; })
    return F::setup_passes;
  else
    return 1;
}

template <class F>
inline constexpr bool kHasSetup = !std::is_same_v<typename F::Setup, NoSetup>;

template <class F, class P>
inline constexpr bool kCoefficientReadsSetup =
    requires(const typename F::Setup& s, const P& p) { F::coefficient(s, p); };

template <class F, class P, class Value>
inline constexpr bool kTermReadsSetup =
    requires(const typename F::Setup& s, const P& p, const Value& f) { F::term(s, p, f, f); };

template <class F, class P>
auto coefficient_of(const typename F::Setup& s, const P& p) {
  if constexpr (kCoefficientReadsSetup<F, P>)
    return plain(F::coefficient(s, p));
  else
    return plain(F::coefficient(p));
}

template <class F, class P, class Value>
auto term_of(const typename F::Setup& s, const P& p, const Value& f_i, const Value& f_j) {
  if constexpr (kTermReadsSetup<F, P, Value>)
    return plain(F::term(s, p, f_i, f_j));
  else
    return plain(F::term(p, f_i, f_j));
}

/// A field difference (f_j - f_i or w_j - w_i) meeting a coefficient.
template <class F, class Value, class C>
auto combine(const Value& df, const C& c) {
  if constexpr (requires { F::combine(df, c); })
    return plain(F::combine(df, c));
  else if constexpr (std::is_arithmetic_v<Value>)
    return plain(df * c);
  else
    return df.dot(c);
}

template <class F, int D, class Sum>
auto finish_of(const typename F::Setup& s, const Row<D>& row, const Sum& sum) {
  if constexpr (requires { F::finish(s, row, sum); })
    return plain(F::finish(s, row, sum));
  else if constexpr (requires { F::finish_scale(s, row); })
    return plain(F::finish_scale(s, row) * sum);
  else
    return sum;
}

template <class F, class P>
void setup_pair_of(typename F::Setup& s, const P& p, int pass) {
  if constexpr (setup_passes<F>() > 1)
    F::setup_pair(s, p, pass);
  else
    F::setup_pair(s, p);
}

template <class F, int D>
void setup_finish_of(typename F::Setup& s, const Row<D>& row, int pass) {
  if constexpr (requires { F::setup_finish(s, row, pass); })
    F::setup_finish(s, row, pass);
  else if constexpr (requires { F::setup_finish(s, row); })
    F::setup_finish(s, row);
}

/// Every setup pass over row i's neighbours j != i, each finished in turn.
template <class F, bool Wrap, class K, int D>
void run_setup(typename F::Setup& s, const K& W, const Row<D>& row) {
  for (int pass = 0; pass < setup_passes<F>(); ++pass) {
    for (Index j : row.v.nl.row(row.i)) {
      if (j == row.i) continue;
      setup_pair_of<F>(s, Pair<D, K, Wrap>(row, W, j), pass);
    }
    setup_finish_of<F>(s, row, pass);
  }
}

inline void check_field_size(std::size_t got, std::size_t n) {
  if (got != n)
    throw std::invalid_argument("field has " + std::to_string(got) + " values for " +
                                std::to_string(n) + " particles");
}

}  // namespace detail

/// fn.template operator()<Wrap>(KernelOf<D, Shape>) for the kernel's shape
/// and whether displacements wrap (periodic directions): what a loop decides
/// once, not per pair.
template <int D, class Fn>
void visit_loop(const ParticleSet<D>& ps, const Kernel<D>& W, Fn&& fn) {
  visit_kernel(W, [&](const auto& K) {
    if (ps.has_periodicity())
      fn.template operator()<true>(K);
    else
      fn.template operator()<false>(K);
  });
}

/// Whether F is linear in the field differences (has coefficients) for pairs P.
template <class F, class P = ProbePair<2>>
inline constexpr bool kLinear = detail::kCoefficientReadsSetup<F, P> ||
                                requires(const P& p) { F::coefficient(p); };

/// Whether F's set-up takes passes over the row of its own, before the
/// terms: it has several passes, or the terms (a linear formula's
/// coefficients) read the finished set-up. Otherwise it is summed in the
/// terms' pass (evaluate_row), and keeping it (SetupCache) saves no pass.
template <class F, class P = ProbePair<2>, class Value = double>
inline constexpr bool kSetupHasOwnPass =
    detail::kHasSetup<F> &&
    (detail::setup_passes<F>() > 1 ||
     (kLinear<F, P> ? detail::kCoefficientReadsSetup<F, P> : detail::kTermReadsSetup<F, P, Value>));

/// Formula F at particle i: finish(sum over the neighbour row). K is a
/// KernelOf; Wrap = false if the set has no periodic direction.
template <class F, bool Wrap = true, class K, int D, class Value>
auto evaluate_row(const View<D>& v, const K& kernel, std::span<const Value> field, std::size_t i) {
  const K W = kernel;  // a local copy: its constants live in registers
  using P = Pair<D, K, Wrap>;
  using Setup = typename F::Setup;
  constexpr bool linear = kLinear<F, P>;
  // The setup is summed in the same pass as the terms unless they need it.
  constexpr bool own_pass = kSetupHasOwnPass<F, P, Value>;
  constexpr bool fused = detail::kHasSetup<F> && !own_pass;

  const Row<D> row(v, i);
  Setup s{};
  if constexpr (own_pass) detail::run_setup<F, Wrap>(s, W, row);
  const Value f_i = field[i];
  const Value* f = field.data();
  auto contribution = [&](const P& p) {
    if constexpr (linear)
      return detail::combine<F>(detail::plain(f[p.j] - f_i), detail::coefficient_of<F>(s, p));
    else
      return detail::term_of<F>(s, p, f_i, f[p.j]);
  };
  using Sum = std::invoke_result_t<decltype(contribution), const P&>;
  Sum sum = detail::zero<Sum>();
  // Whether the loop may run over i itself too (pair.hpp: self_pair_vanishes).
  constexpr bool with_self = linear && detail::self_pair_vanishes<F, K>();
  auto add = [&](std::size_t j) {
    const P p(row, W, j);
    if constexpr (fused)
      if (linear || j != i) detail::setup_pair_of<F>(s, p, 0);  // linear: i only if with_self
    sum += contribution(p);
  };
  const Index* const first = v.nl.indices.data() + v.nl.offsets[i];
  const Index* const last = v.nl.indices.data() + v.nl.offsets[i + 1];
  if constexpr (with_self) {
    // The self pair adds exactly +-0 to the setup and the sum (F says so),
    // which leaves their bits as they were (a sum that starts at +0 is never
    // -0): one loop over the row. Searching for i in the row, or branching
    // on it, mispredicts about once per row of a disordered set.
    for (const Index* it = first; it != last; ++it) add(*it);
  } else if constexpr (linear) {
    // A linear formula's self pair contributes (f_i - f_i) c_ii = 0 (its
    // coefficient may not even be finite there: spiky's lapW(0)); the row is
    // sorted, so the pairs before and after i are two plain loops.
    const Index* self = std::lower_bound(first, last, static_cast<Index>(i));
    for (const Index* it = first; it != self; ++it) add(*it);
    if (self != last && *self == i) ++self;
    for (const Index* it = self; it != last; ++it) add(*it);
  } else {
    for (const Index* it = first; it != last; ++it) add(*it);
  }
  if constexpr (fused) detail::setup_finish_of<F>(s, row, 0);
  return detail::finish_of<F>(s, row, sum);
}

/// The weights of linear formula F's row i: calls visit(k, j, w_ij) for each
/// position k of the neighbour row with j != i, where w_ij = finish(c_ij) is
/// the weight of (f_j - f_i), so that sum_j w_ij (f_j - f_i) is the operator.
/// Returns the position of i itself in its row (the row's end if absent).
template <class F, bool Wrap = true, class K, int D, class Visit>
std::uint64_t for_each_weight(const View<D>& v, const K& W, std::size_t i, Visit&& visit) {
  using P = Pair<D, K, Wrap>;
  static_assert(kLinear<F, P>, "only a formula linear in f_j - f_i has matrix weights");
  const Row<D> row(v, i);
  typename F::Setup s{};
  if constexpr (detail::kHasSetup<F>) detail::run_setup<F, Wrap>(s, W, row);
  const std::uint64_t end = v.nl.offsets[i + 1];
  std::uint64_t self = end;
  for (std::uint64_t k = v.nl.offsets[i]; k < end; ++k) {
    const std::size_t j = v.nl.indices[k];
    if (j == i) {
      self = k;
      continue;
    }
    visit(k, j, detail::finish_of<F>(s, row, detail::coefficient_of<F>(s, P(row, W, j))));
  }
  return self;
}

/// A linear formula's rows, kept for many fields: every row's set-up and
/// every pair's coefficient c_ij (before the finish), in the neighbour
/// list's order (the self pair's slot unused). Applying them is a sparse
/// product: the same numbers summed in the same order as evaluate_row, so
/// the same bits.
template <class F, int D>
struct LinearRows {
  using Setup = typename F::Setup;
  using Probe = ProbePair<D>;
  using Coefficient = decltype(detail::coefficient_of<F>(std::declval<const Setup&>(), std::declval<const Probe&>()));
  std::vector<Setup> setups;
  std::vector<Coefficient> c;
};

/// Formula F's LinearRows on a view (F linear: kLinear).
template <class F, int D>
LinearRows<F, D> linear_rows(const View<D>& v, const Kernel<D>& W) {
  LinearRows<F, D> out;
  out.setups.resize(v.ps.size());
  out.c.assign(v.nl.indices.size(), detail::zero<typename LinearRows<F, D>::Coefficient>());
  visit_loop(v.ps, W, [&]<bool Wrap>(const auto& kernel) {
    using K = std::decay_t<decltype(kernel)>;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < out.setups.size(); ++i) {
      const K local = kernel;
      const Row<D> row(v, i);
      auto& s = out.setups[i];
      if constexpr (detail::kHasSetup<F>) detail::run_setup<F, Wrap>(s, local, row);
      for (std::uint64_t k = v.nl.offsets[i]; k < v.nl.offsets[i + 1]; ++k) {
        const std::size_t j = v.nl.indices[k];
        if (j != i) out.c[k] = detail::coefficient_of<F>(s, Pair<D, K, Wrap>(row, local, j));
      }
    }
  });
  return out;
}

/// Formula F at the selected rows from its LinearRows: evaluate<F>'s bits.
template <class F, int D, class Value>
auto evaluate(const View<D>& v, const LinearRows<F, D>& kept, std::span<const Value> field,
              const RowSelection& rows = {}) {
  const std::size_t n = v.ps.size();
  detail::check_field_size(field.size(), n);
  rows.check(n);
  const std::size_t m = rows.size(n);
  using Sum = decltype(detail::combine<F>(detail::plain(field[0] - field[0]), kept.c[0]));
  using R = decltype(detail::finish_of<F>(kept.setups[0], std::declval<const Row<D>&>(), std::declval<const Sum&>()));
  std::vector<R> out(m);
  const Value* f = field.data();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = rows(k);
    const Row<D> row(v, i);
    const Value f_i = f[i];
    Sum sum = detail::zero<Sum>();
    for (std::uint64_t q = v.nl.offsets[i]; q < v.nl.offsets[i + 1]; ++q) {
      const std::size_t j = v.nl.indices[q];
      if (j != i) sum += detail::combine<F>(detail::plain(f[j] - f_i), kept.c[q]);
    }
    out[k] = detail::finish_of<F>(kept.setups[i], row, sum);
  }
  return out;
}

/// Formula F at the selected rows of a view with kernel W; NaN everywhere
/// when F::undefined_for(kernel) says it has no value. The kernel's shape is
/// chosen once, here, not per pair.
template <class F, int D, class Value>
auto evaluate(const View<D>& v, const Kernel<D>& W, std::span<const Value> field,
              const RowSelection& rows = {}) {
  const std::size_t n = v.ps.size();
  detail::check_field_size(field.size(), n);
  rows.check(n);
  using R = decltype(evaluate_row<F>(v, std::declval<const KernelOf<D, kernel_shape::Poly6>&>(), field, 0));
  const std::size_t m = rows.size(n);
  std::vector<R> out(m);
  if constexpr (requires { F::undefined_for(KernelType{}); }) {
    if (F::undefined_for(W.type())) {
      out.assign(m, detail::not_a_number<R>());
      return out;
    }
  }
  visit_loop(v.ps, W, [&]<bool Wrap>(const auto& K) {
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < m; ++k) out[k] = evaluate_row<F, Wrap>(v, K, field, rows(k));
  });
  return out;
}

/// Formula F at the selected rows of a discretization.
template <class F, int D, class Value>
auto evaluate(const Discretization<D>& d, std::span<const Value> field, const RowSelection& rows = {}) {
  return evaluate<F>(view_of(d), d.W, field, rows);
}

}  // namespace sphv::formula
