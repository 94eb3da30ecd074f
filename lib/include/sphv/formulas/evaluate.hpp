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

namespace detail {
/// The type of a row's sum: what a pair contributes.
template <class F, class P, class Value, bool Linear>
struct SumOf {
  using type = decltype(combine<F>(plain(std::declval<Value>() - std::declval<Value>()),
                                   coefficient_of<F>(std::declval<const typename F::Setup&>(),
                                                     std::declval<const P&>())));
};
template <class F, class P, class Value>
struct SumOf<F, P, Value, false> {
  using type = decltype(term_of<F>(std::declval<const typename F::Setup&>(), std::declval<const P&>(),
                                   std::declval<const Value&>(), std::declval<const Value&>()));
};

/// One row of formula F being summed: particle i's setup and sum, and the
/// row's pairs as positions k = 0 .. count-1 of its neighbour list. K is a
/// KernelOf; Wrap = false if the set has no periodic direction.
template <class F, bool Wrap, class K, int D, class Value>
class RowSum {
 public:
  using P = Pair<D, K, Wrap>;
  using Setup = typename F::Setup;
  static constexpr bool kLinearRow = kLinear<F, P>;
  // The setup is summed in the same pass as the terms unless they need it.
  static constexpr bool kOwnPass = kSetupHasOwnPass<F, P, Value>;
  static constexpr bool kFused = kHasSetup<F> && !kOwnPass;
  // Whether the pairs include i itself (pair.hpp: self_pair_vanishes). The
  // self pair adds exactly +-0 to the setup and the sum (F says so), which
  // leaves their bits as they were (a sum that starts at +0 is never -0):
  // no search for i. Searching for it, or branching on it, mispredicts about
  // once per row of a disordered set. A linear formula's self pair otherwise
  // contributes (f_i - f_i) c_ii = 0 (its coefficient may not even be finite
  // there: spiky's lapW(0)), so it is skipped; any other formula's terms
  // include it.
  static constexpr bool kWithSelf = !kLinearRow || self_pair_vanishes<F, K>();

  // Forced inline, each of them: out of line, the row's setup and sum live
  // in memory and every pair is a call (2-7x slower, measured when
  // operators.cpp ran out of GCC's inlining budget; lib/CMakeLists.txt).
  [[gnu::always_inline]] RowSum(const View<D>& v, const K& W, const Value* f, std::size_t i)
      : W_(W), row_(v, i), f_i_(f[i]), first_(v.nl.indices.data() + v.nl.offsets[i]),
        count_(v.nl.offsets[i + 1] - v.nl.offsets[i]), self_at_(count_) {
    if constexpr (kOwnPass) run_setup<F, Wrap>(s_, W_, row_);
    if constexpr (!kWithSelf) {
      // The row is sorted: i is found once, and position k >= self_at_ skips it.
      const Index* const last = first_ + count_;
      const Index* const self = std::lower_bound(first_, last, static_cast<Index>(i));
      if (self != last && *self == i) {
        self_at_ = static_cast<std::size_t>(self - first_);
        --count_;
      }
    }
  }

  /// The number of pairs add takes.
  [[gnu::always_inline]] std::size_t count() const { return count_; }

  /// Adds the row's pair at position k < count(); f is the field.
  [[gnu::always_inline]] void add(std::size_t k, const Value* f) {
    const std::size_t j = kWithSelf ? first_[k] : first_[k + (k >= self_at_ ? 1 : 0)];
    const P p(row_, W_, j);
    if constexpr (kFused)
      if (kLinearRow || j != row_.i) setup_pair_of<F>(s_, p, 0);  // linear: i only if kWithSelf
    if constexpr (kLinearRow)
      sum_ += combine<F>(plain(f[j] - f_i_), coefficient_of<F>(s_, p));
    else
      sum_ += term_of<F>(s_, p, f_i_, f[j]);
  }

  /// The row's value, once every pair is added.
  [[gnu::always_inline]] auto result() {
    if constexpr (kFused) setup_finish_of<F>(s_, row_, 0);
    return finish_of<F>(s_, row_, sum_);
  }

 private:
  using Sum = typename SumOf<F, P, Value, kLinearRow>::type;

  const K& W_;
  Row<D> row_;
  Setup s_{};
  Value f_i_;
  Sum sum_ = zero<Sum>();
  const Index* first_;
  std::size_t count_, self_at_;
};
}  // namespace detail

/// Formula F at particle i: finish(sum over the neighbour row). K is a
/// KernelOf; Wrap = false if the set has no periodic direction.
template <class F, bool Wrap = true, class K, int D, class Value>
auto evaluate_row(const View<D>& v, const K& kernel, std::span<const Value> field, std::size_t i) {
  const K W = kernel;  // a local copy: its constants live in registers
  const Value* f = field.data();
  detail::RowSum<F, Wrap, K, D, Value> r(v, W, f, i);
  for (std::size_t k = 0; k < r.count(); ++k) r.add(k, f);
  return r.result();
}

/// Formula F at particles a and b, into out_a and out_b: evaluate_row's
/// values, bit for bit, with the two rows' pairs added in turn. Each row's
/// sums are chains of dependent adds (one thread, neighbour order: the
/// reason results do not depend on the thread count); two rows give the
/// processor two independent chains. In 2D the consistent Laplacians run
/// 10-13 % faster this way, the other operators within a few per cent
/// (README, "the eleventh pass"); in 3D two rows do not fit the registers.
template <class F, bool Wrap = true, class K, int D, class Value, class R>
void evaluate_two_rows(const View<D>& v, const K& kernel, std::span<const Value> field, std::size_t a,
                       std::size_t b, R& out_a, R& out_b) {
  const K W = kernel;
  const Value* f = field.data();
  detail::RowSum<F, Wrap, K, D, Value> ra(v, W, f, a), rb(v, W, f, b);
  const std::size_t common = std::min(ra.count(), rb.count());
  for (std::size_t k = 0; k < common; ++k) {
    ra.add(k, f);
    rb.add(k, f);
  }
  for (std::size_t k = common; k < ra.count(); ++k) ra.add(k, f);
  for (std::size_t k = common; k < rb.count(); ++k) rb.add(k, f);
  out_a = ra.result();
  out_b = rb.result();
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
    if constexpr (D == 2) {
      // Rows 2q and 2q + 1 together (evaluate_two_rows), an odd last row alone.
      const std::size_t twos = m / 2;
#pragma omp parallel for schedule(static)
      for (std::size_t q = 0; q < twos; ++q)
        evaluate_two_rows<F, Wrap>(v, K, field, rows(2 * q), rows(2 * q + 1), out[2 * q], out[2 * q + 1]);
      if (m % 2 == 1) out[m - 1] = evaluate_row<F, Wrap>(v, K, field, rows(m - 1));
    } else {
      // In 3D two rows' state (the corrected gradient's 6 moment sums and 3
      // sums each) outgrows the 16 SSE registers: pairs measured 0-7 % slower.
#pragma omp parallel for schedule(static)
      for (std::size_t k = 0; k < m; ++k) out[k] = evaluate_row<F, Wrap>(v, K, field, rows(k));
    }
  });
  return out;
}

/// Formula F at the selected rows of a discretization.
template <class F, int D, class Value>
auto evaluate(const Discretization<D>& d, std::span<const Value> field, const RowSelection& rows = {}) {
  return evaluate<F>(view_of(d), d.W, field, rows);
}

}  // namespace sphv::formula
