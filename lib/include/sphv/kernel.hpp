#pragma once
// Smoothing kernels of docs/method.md §2.
//
// Convention: h is the support radius of every kernel (W = 0 for r >= h),
// q = r / h. A Kernel is a small value built for one h and one dimension, so
// kernels with different radii coexist in one process (no static state).
//
// Each kernel provides, as functions of r = |r_ij|:
//   W(r), dW(r) = W'(r), dW_over_r(r) = W'(r)/r (with its finite limit at
//   r = 0 where one exists), d2W(r) = W''(r), and
//   lapW(r) = W'' + (D-1) W'/r   (docs/method.md §1),
//   gradW(r_ij) = W'(r) r_ij / r (zero at r = 0 by symmetry).
// spiky has W'(0) != 0, so W'/r and lapW are +-infinite at r = 0: a formula
// that needs lapW(0) (the basic Laplacian) reports NaN for spiky.
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "sphv/vec.hpp"

namespace sphv {

enum class KernelType { Poly6, Spiky, Cubic, Quintic, WendlandC2, WendlandC4, Gaussian };

inline constexpr std::array<KernelType, 7> kAllKernels = {
    KernelType::Poly6,      KernelType::Spiky,      KernelType::Cubic,   KernelType::Quintic,
    KernelType::WendlandC2, KernelType::WendlandC4, KernelType::Gaussian};

/// The command-line name of a kernel (docs/method.md §2): poly6, spiky, cubic, ...
std::string_view kernel_name(KernelType t);
/// Parses a command-line kernel name; nullopt when unknown.
std::optional<KernelType> parse_kernel(std::string_view name);
/// One line describing the kernel and its source, for `sphv list kernels`.
std::string_view kernel_description(KernelType t);

/// Normalisation constant sigma of docs/method.md §2 for dimension d and support h.
double kernel_sigma(KernelType t, int d, double h);

/// What a kernel shape reads, fixed by (type, dimension, h).
struct KernelConstants {
  double h, h2, inv_h, inv_h2;
  double sigma;  ///< the normalisation of docs/method.md §2
  double s2;     ///< sigma / h^2
  /// The support test r < h on r^2 without a square root: the least double
  /// whose square root is >= h, so r2 < r2_support exactly when sqrt(r2) < h.
  /// (h2 = fl(h^2) itself can differ from it in the last bit; on a lattice
  /// with neighbours at exactly |r_ij| = h that decides whether a tied pair
  /// counts, which shows for the Gaussian, the one kernel with W(h-) != 0.)
  double r2_support;
  /// gradW's test: r2 < h2 and sqrt(r2) < h, i.e. r2 < min(h2, r2_support).
  double r2_gradient;
};

/// The shapes of docs/method.md §2, each written once: W, W'/r and W'' on
/// 0 <= r < h (the callers apply the cutoff), from r and r2 = r^2. A shape
/// with needs_r = false reads r2 only (poly6 and the Gaussian are functions
/// of r^2: no square root); the others get r as well. finite_at_zero says
/// whether W'/r is finite at r = 0 (not for spiky).
namespace kernel_shape {

struct Poly6 {
  static constexpr KernelType type = KernelType::Poly6;
  static constexpr bool finite_at_zero = true;  ///< W'/r at r = 0
  static constexpr bool needs_r = false;
  static double W(const KernelConstants& c, double, double r2) {
    const double a = c.h2 - r2;
    return c.sigma * a * a * a;
  }
  static double dW_over_r(const KernelConstants& c, double, double r2) {
    const double a = c.h2 - r2;
    return -6.0 * c.sigma * a * a;
  }
  static double d2W(const KernelConstants& c, double, double r2) {
    return -6.0 * c.sigma * (c.h2 - r2) * (c.h2 - 5.0 * r2);
  }
};

struct Spiky {
  static constexpr KernelType type = KernelType::Spiky;
  static constexpr bool finite_at_zero = false;
  static constexpr bool needs_r = true;
  static double W(const KernelConstants& c, double r, double) {
    const double a = c.h - r;
    return c.sigma * a * a * a;
  }
  static double dW(const KernelConstants& c, double r, double) {
    const double a = c.h - r;
    return -3.0 * c.sigma * a * a;
  }
  /// W'(0) != 0: W'/r diverges at r = 0.
  static double dW_over_r(const KernelConstants& c, double r, double) {
    if (r == 0.0) return -std::numeric_limits<double>::infinity();
    const double a = c.h - r;
    return -3.0 * c.sigma * a * a / r;
  }
  static double d2W(const KernelConstants& c, double r, double) { return 6.0 * c.sigma * (c.h - r); }
};

struct Cubic {
  static constexpr KernelType type = KernelType::Cubic;
  static constexpr bool finite_at_zero = true;  ///< W'/r at r = 0
  static constexpr bool needs_r = true;
  static double W(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h;
    if (q <= 0.5) return c.sigma * (6.0 * q * q * q - 6.0 * q * q + 1.0);
    const double a = 1.0 - q;
    return 2.0 * c.sigma * a * a * a;
  }
  static double dW(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h;
    if (q <= 0.5) return c.sigma * (18.0 * q * q - 12.0 * q) * c.inv_h;
    const double a = 1.0 - q;
    return -6.0 * c.sigma * a * a * c.inv_h;
  }
  static double dW_over_r(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h;
    if (q <= 0.5) return c.s2 * (18.0 * q - 12.0);
    const double a = 1.0 - q;
    return -6.0 * c.s2 * a * a / q;
  }
  static double d2W(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h;
    if (q <= 0.5) return c.s2 * (36.0 * q - 12.0);
    return 12.0 * c.s2 * (1.0 - q);
  }
};

struct Quintic {
  static constexpr KernelType type = KernelType::Quintic;
  static constexpr bool finite_at_zero = true;  ///< W'/r at r = 0
  static constexpr bool needs_r = true;
  static double W(const KernelConstants& c, double r, double) {
    const double s = 3.0 * (r * c.inv_h);
    auto p5 = [](double a) { return a > 0.0 ? a * a * a * a * a : 0.0; };
    return c.sigma * (p5(3.0 - s) - 6.0 * p5(2.0 - s) + 15.0 * p5(1.0 - s));
  }
  static double dW_over_r(const KernelConstants& c, double r, double) {
    const double s = 3.0 * (r * c.inv_h);
    if (s < 1.0) {
      // sum_k c_k (a_k - s)^4 = 24 s - 24 s^3 + 10 s^4 when all three terms
      // are active, so W'/r = -45 sigma / h^2 (24 - 24 s^2 + 10 s^3).
      return -45.0 * c.s2 * (24.0 - 24.0 * s * s + 10.0 * s * s * s);
    }
    auto p4 = [](double a) { return a > 0.0 ? a * a * a * a : 0.0; };
    const double f = p4(3.0 - s) - 6.0 * p4(2.0 - s);
    return -45.0 * c.s2 * f / s;
  }
  static double d2W(const KernelConstants& c, double r, double) {
    const double s = 3.0 * (r * c.inv_h);
    auto p3 = [](double a) { return a > 0.0 ? a * a * a : 0.0; };
    return 180.0 * c.s2 * (p3(3.0 - s) - 6.0 * p3(2.0 - s) + 15.0 * p3(1.0 - s));
  }
};

struct WendlandC2 {
  static constexpr KernelType type = KernelType::WendlandC2;
  static constexpr bool finite_at_zero = true;  ///< W'/r at r = 0
  static constexpr bool needs_r = true;
  static double W(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h, a = 1.0 - q, a2 = a * a;
    return c.sigma * a2 * a2 * (1.0 + 4.0 * q);
  }
  static double dW_over_r(const KernelConstants& c, double r, double) {
    const double a = 1.0 - r * c.inv_h;
    return -20.0 * c.s2 * a * a * a;
  }
  static double d2W(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h, a = 1.0 - q;
    return -20.0 * c.s2 * a * a * (1.0 - 4.0 * q);
  }
};

struct WendlandC4 {
  static constexpr KernelType type = KernelType::WendlandC4;
  static constexpr bool finite_at_zero = true;  ///< W'/r at r = 0
  static constexpr bool needs_r = true;
  static double W(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h, a = 1.0 - q, a2 = a * a;
    return c.sigma * a2 * a2 * a2 * (1.0 + 6.0 * q + 35.0 / 3.0 * q * q);
  }
  static double dW_over_r(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h, a = 1.0 - q, a2 = a * a;
    return -56.0 / 3.0 * c.s2 * a2 * a2 * a * (1.0 + 5.0 * q);
  }
  static double d2W(const KernelConstants& c, double r, double) {
    const double q = r * c.inv_h, a = 1.0 - q, a2 = a * a;
    return -56.0 / 3.0 * c.s2 * a2 * a2 * (1.0 + 4.0 * q - 35.0 * q * q);
  }
};

struct Gaussian {
  static constexpr KernelType type = KernelType::Gaussian;
  static constexpr bool finite_at_zero = true;  ///< W'/r at r = 0
  static constexpr bool needs_r = false;
  static double W(const KernelConstants& c, double, double r2) {
    return c.sigma * std::exp(-9.0 * (r2 * c.inv_h2));
  }
  static double dW_over_r(const KernelConstants& c, double, double r2) {
    return -18.0 * c.s2 * std::exp(-9.0 * (r2 * c.inv_h2));
  }
  static double d2W(const KernelConstants& c, double, double r2) {
    const double q2 = r2 * c.inv_h2;
    return c.s2 * (324.0 * q2 - 18.0) * std::exp(-9.0 * q2);
  }
};

/// W'(r): a shape's own, or (W'/r) r for the shapes with W'(0) = 0.
template <class S>
double dW(const KernelConstants& c, double r, double r2) {
  if constexpr (requires { S::dW(c, r, r2); })
    return S::dW(c, r, r2);
  else
    return S::dW_over_r(c, r, r2) * r;
}

}  // namespace kernel_shape

/// fn.template operator()<Shape>() for the shape of kernel type t.
template <class Fn>
decltype(auto) with_kernel_shape(KernelType t, Fn&& fn) {
  namespace ks = kernel_shape;
  switch (t) {
    case KernelType::Poly6: return fn.template operator()<ks::Poly6>();
    case KernelType::Spiky: return fn.template operator()<ks::Spiky>();
    case KernelType::Cubic: return fn.template operator()<ks::Cubic>();
    case KernelType::Quintic: return fn.template operator()<ks::Quintic>();
    case KernelType::WendlandC2: return fn.template operator()<ks::WendlandC2>();
    case KernelType::WendlandC4: return fn.template operator()<ks::WendlandC4>();
    case KernelType::Gaussian: return fn.template operator()<ks::Gaussian>();
  }
  throw std::logic_error("unknown KernelType");
}

/// A kernel of one type, chosen at run time: each call dispatches on the
/// type. Operators instead dispatch once per loop (visit_kernel) and run
/// with a KernelOf, whose calls are inlined.
template <int D>
class Kernel {
  static_assert(D == 2 || D == 3, "sphv supports 2D and 3D");

 public:
  /// Throws std::invalid_argument unless h is finite and positive.
  Kernel(KernelType type, double h);

  KernelType type() const { return type_; }
  double h() const { return c_.h; }
  double support() const { return c_.h; }
  double sigma() const { return c_.sigma; }
  const KernelConstants& constants() const { return c_; }

  double W(double r) const { return radial(r, [&]<class S>() { return S::W(c_, r, r * r); }); }
  double dW(double r) const {
    return radial(r, [&]<class S>() { return kernel_shape::dW<S>(c_, r, r * r); });
  }
  double dW_over_r(double r) const {
    return radial(r, [&]<class S>() { return S::dW_over_r(c_, r, r * r); });
  }
  double d2W(double r) const { return radial(r, [&]<class S>() { return S::d2W(c_, r, r * r); }); }
  double lapW(double r) const { return d2W(r) + (D - 1) * dW_over_r(r); }

  /// grad_i W(r_i - r_j): W'(r) e_ij, odd in r_ij; zero at r_ij = 0.
  Vec<D> gradW(const Vec<D>& rij) const {
    const double r2 = rij.squaredNorm();
    if (r2 == 0.0 || r2 >= c_.r2_gradient) return Vec<D>::Zero();
    return dW_over_r(std::sqrt(r2)) * rij;
  }

  // The interface of KernelOf (r and r2 = r^2 of one pair), so that a pair
  // loop also runs with the run-time kernel (formula::Pair<D, Kernel<D>>),
  // dispatching per call: the values of the r-based functions above.
  static constexpr bool needs_r = true;
  static constexpr bool finite_at_zero = false;  // not known without the type: assume not
  double W(double r, double /*r2*/) const { return W(r); }
  double dW_over_r(double r, double /*r2*/) const { return dW_over_r(r); }
  double lapW(double r, double /*r2*/) const { return lapW(r); }
  Vec<D> gradW(const Vec<D>& rij, double /*r*/, double /*r2*/) const { return gradW(rij); }
  /// gradW(r_ij) = gradW_over_r(r, r2) r_ij (0 at r = 0 and outside the support).
  double gradW_over_r(double r, double r2) const {
    return r2 == 0.0 || r2 >= c_.r2_gradient ? 0.0 : dW_over_r(r);
  }

 private:
  template <class Fn>
  double radial(double r, Fn&& fn) const {
    if (r >= c_.h) return 0.0;
    return with_kernel_shape(type_, std::forward<Fn>(fn));
  }
  KernelType type_;
  KernelConstants c_;
};

/// A kernel whose shape S is known at compile time (visit_kernel), for
/// operator loops: no dispatch per call, r only where S needs it. Every
/// value takes r2 = |r_ij|^2 and r = sqrt(r2) (any value when !needs_r);
/// all vanish for r2 >= h^2, and gradW at r = 0.
template <int D, class S>
class KernelOf {
 public:
  using Shape = S;
  static constexpr bool needs_r = S::needs_r;
  static constexpr bool finite_at_zero = S::finite_at_zero;  ///< W'/r, so lapW, at r = 0
  explicit KernelOf(const Kernel<D>& k) : c_(k.constants()) {}

  double h() const { return c_.h; }
  // Each value is computed, then selected: no branch per pair, and the
  // shape's constant factors stay out of the loop.
  double W(double r, double r2) const { return inside(S::W(c_, r, r2), r2); }
  double dW_over_r(double r, double r2) const { return inside(S::dW_over_r(c_, r, r2), r2); }
  double lapW(double r, double r2) const {
    return inside(S::d2W(c_, r, r2) + (D - 1) * S::dW_over_r(c_, r, r2), r2);
  }
  Vec<D> gradW(const Vec<D>& rij, double r, double r2) const { return gradW_over_r(r, r2) * rij; }
  /// gradW's factor: gradW(r_ij) = gradW_over_r(r, r2) r_ij, W'/r within
  /// the gradient's support (r2_gradient), else 0. At r = 0, where gradW is
  /// 0, the factor is W'(0)/r's finite limit or 0.
  double gradW_over_r(double r, double r2) const {
    // W'/r r_ij is 0 at r_ij = 0 where W'/r is finite; spiky's is not.
    const double f = S::dW_over_r(c_, r, r2);
    return (S::finite_at_zero || r2 > 0.0) && r2 < c_.r2_gradient ? f : 0.0;
  }

 private:
  /// r < h, as Kernel's r-based functions test it.
  double inside(double value, double r2) const { return r2 < c_.r2_support ? value : 0.0; }
  KernelConstants c_;
};

/// fn(KernelOf<D, Shape>) for the kernel's shape: the one dispatch of a loop.
template <int D, class Fn>
decltype(auto) visit_kernel(const Kernel<D>& k, Fn&& fn) {
  return with_kernel_shape(k.type(), [&]<class S>() -> decltype(auto) { return fn(KernelOf<D, S>(k)); });
}

extern template class Kernel<2>;
extern template class Kernel<3>;

}  // namespace sphv
