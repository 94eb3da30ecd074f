// The incompressible SPH time stepper of docs/method.md §5 (time_stepper.hpp).
#include "sphv/time_stepper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "sphv/operators.hpp"
#include "sphv/particle_shifting.hpp"

namespace sphv {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

}  // namespace

TimeStepLimits time_step_limits(double dx, double nu, double speed, double cfl,
                                double viscous_number) {
  if (!(dx > 0.0 && std::isfinite(dx))) throw std::invalid_argument("dx must be finite and > 0");
  if (!(nu >= 0.0 && std::isfinite(nu))) throw std::invalid_argument("viscosity must be >= 0");
  if (!(speed >= 0.0 && std::isfinite(speed)))
    throw std::invalid_argument("reference speed must be finite and >= 0");
  if (!(cfl > 0.0) || !(viscous_number > 0.0))
    throw std::invalid_argument("CFL and viscous numbers must be > 0");
  TimeStepLimits l;
  l.cfl = speed > 0.0 ? cfl * dx / speed : kInf;
  l.viscous = nu > 0.0 ? viscous_number * dx * dx / nu : kInf;
  return l;
}

double choose_time_step(std::optional<double> requested, const TimeStepLimits& limits) {
  if (requested) {
    const double dt = *requested;
    if (!(dt > 0.0 && std::isfinite(dt)))
      throw std::invalid_argument("requested time step " + num(dt) + " must be finite and > 0");
    if (dt > limits.cfl)
      throw std::invalid_argument("requested time step " + num(dt) +
                                  " breaks the CFL limit cfl*dx/U = " + num(limits.cfl));
    if (dt > limits.viscous)
      throw std::invalid_argument("requested time step " + num(dt) +
                                  " breaks the viscous limit c*dx^2/nu = " + num(limits.viscous));
    if (dt > limits.advective_diffusive)
      throw std::invalid_argument("requested time step " + num(dt) +
                                  " breaks the explicit-advection limit nu/U^2 = " +
                                  num(limits.advective_diffusive) + " of Eulerian runs");
    return dt;
  }
  const double dt = limits.limit();
  if (!std::isfinite(dt))
    throw std::invalid_argument(
        "no time-step limit applies (zero speed and zero viscosity): give a time step");
  return dt;
}

namespace {

// docs/method.md §4: every non-periodic face gets a band as wide as h, on
// the fluid's lattice; periodic directions get none.
template <int D>
LayoutOptions lattice_options(const FlowDomain<D>& domain, const StepperOptions<D>& opt) {
  LayoutOptions lo;
  lo.dx = opt.dx;
  lo.rho_ref = opt.rho0_reference;
  lo.face_band_width.assign(2 * D, 0.0);
  for (int k = 0; k < D; ++k)
    if (!domain.periodic[k]) lo.face_band_width[2 * k] = lo.face_band_width[2 * k + 1] = opt.h;
  return lo;
}

template <int D>
void check_domain(const FlowDomain<D>& domain, double h) {
  for (int k = 0; k < D; ++k) {
    const double L = domain.box.hi[k] - domain.box.lo[k];
    if (!(L > 0.0 && std::isfinite(L))) throw std::invalid_argument("box sides must be > 0");
    if (domain.periodic[k] && L < 2.0 * h)
      throw std::invalid_argument("a periodic side must be at least 2 h long");
  }
}

}  // namespace

template <int D>
TimeStepper<D>::TimeStepper(FlowDomain<D> domain, StepperOptions<D> opt,
                            const std::function<Vec<D>(const Vec<D>&)>& u0)
    : domain_(std::move(domain)),
      opt_(std::move(opt)),
      W_(opt_.kernel, opt_.h),
      scheme_(make_scheme(opt_.projection.scheme, opt_.projection.laplacian)) {
  check_options();
  build_lattice();
  set_initial_velocity(u0);
  choose_step();
  refresh();
  set_wall_velocities(v_);
}

template <int D>
void TimeStepper<D>::check_options() const {
  if (!(opt_.dx > 0.0 && std::isfinite(opt_.dx)))
    throw std::invalid_argument("dx must be finite and > 0");
  if (!(opt_.nu >= 0.0)) throw std::invalid_argument("viscosity must be >= 0");
  if (!opt_.body_force.allFinite()) throw std::invalid_argument("body force must be finite");
  make_solver(opt_.projection.solver);  // unknown solver: throws before any work
  check_domain(domain_, opt_.h);
}

// The lattice of make_layout (fluid cell-centred in the box, then the band);
// each band particle's mirror point and owning face come with it.
template <int D>
void TimeStepper<D>::build_lattice() {
  const LayoutOptions lo = lattice_options(domain_, opt_);
  Layout<D> lattice = build_layout<D>(domain_.box, lo, W_);
  rho0_ = uniform_lattice_density<D>(domain_.box, lo, W_);
  ps_ = std::move(lattice.particles);
  n_fluid_ = lattice.fluid_count;
  for (const BandParticle<D>& b : lattice.band) {
    mirror_.push_back(b.mirror);
    owner_face_.push_back(b.owner_face);
  }
  for (int k = 0; k < D; ++k)
    if (domain_.periodic[k]) {
      ps_.periodic.lo[k] = domain_.box.lo[k];
      ps_.periodic.period[k] = domain_.box.hi[k] - domain_.box.lo[k];
    }
  ps_.update_periodicity();
}

template <int D>
void TimeStepper<D>::set_initial_velocity(const std::function<Vec<D>(const Vec<D>&)>& u0) {
  v_.assign(ps_.size(), Vec<D>::Zero());
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    v_[i] = u0(ps_.x[i]);
    if (!v_[i].allFinite())
      throw std::invalid_argument("the initial velocity is not finite at particle " +
                                  std::to_string(i));
  }
}

// The CFL and viscous limits, and for Eulerian runs the explicit-advection one.
template <int D>
void TimeStepper<D>::choose_step() {
  limits_ = time_step_limits(opt_.dx, opt_.nu, opt_.reference_speed, opt_.cfl, opt_.viscous_number);
  if (opt_.advection == Advection::Eulerian) {
    if (opt_.shifting.enabled)
      throw std::invalid_argument("particle shifting has no meaning for Eulerian (fixed) particles");
    const double U = opt_.reference_speed;
    if (U > 0.0) {
      if (!(opt_.nu > 0.0))
        throw std::invalid_argument("Eulerian advection needs a viscosity > 0 (explicit central "
                                    "advection is unstable without diffusion)");
      limits_.advective_diffusive = kEulerianAdvectionSafety * 2.0 * opt_.nu / (U * U);
    }
  }
  dt_ = choose_time_step(opt_.dt, limits_);
}

template <int D>
void TimeStepper<D>::refresh() {
  find_neighbors(ps_, W_.h(), nl_);  // into the last step's storage
  update_density(ps_, nl_, W_);
  std::vector<std::uint8_t> fluid(ps_.size(), 0);
  std::fill(fluid.begin(), fluid.begin() + static_cast<std::ptrdiff_t>(n_fluid_), 1);
  ghost_.emplace(ps_, fluid, W_, mirror_);
}

template <int D>
void TimeStepper<D>::set_wall_velocities(std::vector<Vec<D>>& field) const {
  const auto vm = ghost_->interpolate(std::span<const Vec<D>>(field));
  for (std::size_t b = 0; b < vm.size(); ++b) {
    const int face = owner_face_[b];
    const Vec<D>& U = domain_.wall_velocity[static_cast<std::size_t>(face)];
    Vec<D> nrm = Vec<D>::Zero();
    nrm[face / 2] = (face % 2 == 0) ? -1.0 : 1.0;
    Vec<D>& out = field[n_fluid_ + b];
    if (domain_.wall[static_cast<std::size_t>(face)] == WallCondition::NoSlip) {
      out = 2.0 * U - vm[b];  // antisymmetric about U: v = U on the wall
    } else {
      out = vm[b] - 2.0 * (vm[b] - U).dot(nrm) * nrm;  // normal part reflected
    }
  }
}

template <int D>
std::vector<double> TimeStepper<D>::solve_projection(const std::vector<Vec<D>>& w,
                                                     StepDiagnostics& diag) {
  const Discretization<D> d(ps_, nl_, W_);
  const auto ws = std::span<const Vec<D>>(w);
  // Eulerian particles never move: the matrix, and the solver's
  // factorisation or preconditioner, are built on the first step and kept.
  const bool keep = opt_.advection == Advection::Eulerian && opt_.keep_solver;
  Eigen::VectorXd b;
  std::unique_ptr<Solver> fresh;
  if (!(keep && fixed_solver_)) {
    ProjectionSystem sys = assemble_projection(scheme_, d, ws);
    fixed_A_ = std::move(sys.A);
    b = std::move(sys.b);
    fresh = make_solver(opt_.projection.solver, opt_.projection.solver_options);
    fresh->compute(fixed_A_);
    diag.solver_setup = true;
  } else {
    b = assemble_projection_rhs(scheme_, d, ws);
  }
  if (fresh) fixed_solver_ = std::move(fresh);
  Solver& solver = *fixed_solver_;
  const Eigen::Index n = fixed_A_.rows();
  const bool warm = opt_.warm_start && q_.size() == static_cast<std::size_t>(n);
  const Eigen::VectorXd q = warm ? solver.solve_with_guess(b, Eigen::Map<const Eigen::VectorXd>(q_.data(), n))
                                 : solver.solve(b);
  const SolverReport& rep = solver.report();
  diag.solver_iterations = rep.iterations;
  diag.solver_measure = rep.measured;
  diag.solver_converged = rep.converged;
  diag.warm_skipped = rep.guess_accepted;
  diag.solve_seconds = (diag.solver_setup ? rep.setup_seconds : 0.0) + rep.solve_seconds;
  diag.solver_residual = rep.residual;
  if (!rep.converged && opt_.stop_on_solver_failure)
    throw SolveFailure("step " + std::to_string(step_ + 1) + " (t = " + num(t_) + "): solver " +
                       rep.solver + " did not converge: " + rep.message);
  std::vector<double> out(q.data(), q.data() + n);
  remove_fluid_mean(ps_, std::span<double>(out));
  return out;
}

template <int D>
std::size_t TimeStepper<D>::keep_inside() {
  std::size_t crossings = 0;
  const Box<D>& box = domain_.box;
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    Vec<D>& x = ps_.x[i];
    bool crossed = false;
    for (int k = 0; k < D; ++k) {
      const double lo = box.lo[k], hi = box.hi[k];
      if (domain_.periodic[k]) {
        const double L = hi - lo;
        x[k] -= L * std::floor((x[k] - lo) / L);
        if (x[k] >= hi) x[k] -= L;  // rounding at the upper edge
      } else if (x[k] < lo || x[k] > hi) {
        // A fluid particle beyond a wall: reflected back inside (counted;
        // a well-resolved run has none).
        x[k] = x[k] < lo ? 2.0 * lo - x[k] : 2.0 * hi - x[k];
        x[k] = std::clamp(x[k], lo, hi);
        crossed = true;
      }
    }
    crossings += crossed;
  }
  return crossings;
}

template <int D>
void TimeStepper<D>::shift_particles(StepDiagnostics& diag) {
  set_wall_velocities(v_);
  const Discretization<D> d(ps_, nl_, W_);
  std::vector<std::uint8_t> movable(ps_.size(), 0);
  std::fill(movable.begin(), movable.begin() + static_cast<std::ptrdiff_t>(n_fluid_), 1);
  const double cap = opt_.shifting.max_fraction_of_dx * opt_.dx;
  double vmax = 0.0;
  for (std::size_t i = 0; i < n_fluid_; ++i) vmax = std::max(vmax, v_[i].norm());
  const auto dr = opt_.shifting.kind == ShiftingKind::Lind2012
                      ? lind_shift(d, movable, opt_.shifting.coefficient, cap)
                      : xu_shift(d, movable, opt_.shifting.xu_coefficient, vmax * dt_, cap);
  // Velocity follows the shifted particle: v_i += (grad v)_i dr_i (DGAF per component).
  std::vector<double> comp(ps_.size());
  std::vector<Vec<D>> dv(ps_.size(), Vec<D>::Zero());
  for (int k = 0; k < D; ++k) {
    for (std::size_t i = 0; i < ps_.size(); ++i) comp[i] = v_[i][k];
    const auto g = gradient(GradientFormula::Difference, d, std::span<const double>(comp));
    for (std::size_t i = 0; i < n_fluid_; ++i) dv[i][k] = g[i].dot(dr[i]);
  }
  double max_shift = 0.0;
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    ps_.x[i] += dr[i];
    v_[i] += dv[i];
    max_shift = std::max(max_shift, dr[i].norm());
  }
  diag.max_shift = max_shift / opt_.dx;
  diag.wall_crossings += keep_inside();
  refresh();
}

template <int D>
double TimeStepper<D>::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < n_fluid_; ++i) e += 0.5 * ps_.mass[i] * v_[i].squaredNorm();
  return e;
}

template <int D>
StepDiagnostics TimeStepper<D>::step() {
  StepDiagnostics diag;
  diag.step = step_ + 1;
  diag.dt = dt_;
  // The constructor refreshed for step 1; Eulerian particles never move.
  if (step_ > 0 && opt_.advection == Advection::Lagrangian) refresh();
  if (opt_.shifting.enabled) shift_particles(diag);
  set_wall_velocities(v_);
  const Discretization<D> d(ps_, nl_, W_);

  // 3. Momentum without pressure (method.md §5).
  const auto lap = vector_laplacian(opt_.viscous_laplacian, d, std::span<const Vec<D>>(v_));
  std::vector<Vec<D>> w = v_;
  for (std::size_t i = 0; i < n_fluid_; ++i) w[i] = v_[i] + dt_ * (opt_.body_force + opt_.nu * lap[i]);
  if (opt_.advection == Advection::Eulerian) {
    // -(v . grad) v, DGAF gradient of each component (walls carry ghost values).
    std::vector<double> comp(ps_.size());
    for (int k = 0; k < D; ++k) {
      for (std::size_t i = 0; i < ps_.size(); ++i) comp[i] = v_[i][k];
      const auto g = gradient(GradientFormula::Difference, d, std::span<const double>(comp));
      for (std::size_t i = 0; i < n_fluid_; ++i) w[i][k] -= dt_ * v_[i].dot(g[i]);
    }
  }
  set_wall_velocities(w);

  // 4.-5. Projection and correction.
  // The scheme's divergence and gradient (method.md §4; §7 for consistent).
  const auto div_w = divergence(scheme_.rhs_divergence, d, std::span<const Vec<D>>(w));
  q_ = solve_projection(w, diag);
  const auto gq = gradient(scheme_.correction_gradient, d, std::span<const double>(q_));
  for (std::size_t i = 0; i < n_fluid_; ++i) v_[i] = w[i] - gq[i];
  set_wall_velocities(v_);

  // Diagnostics of the corrected field on this configuration.
  const auto div_v = divergence(scheme_.rhs_divergence, d, std::span<const Vec<D>>(v_));
  double s_before = 0.0, s_after = 0.0, m_after = 0.0, vmax = 0.0, rho_err = 0.0;
  double min_d2 = kInf;
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    s_before += div_w[i] * div_w[i];
    s_after += div_v[i] * div_v[i];
    m_after = std::max(m_after, std::abs(div_v[i]));
    vmax = std::max(vmax, v_[i].norm());
    rho_err = std::max(rho_err, std::abs(ps_.rho[i] / rho0_ - 1.0));
    for (Index j : nl_.row(i))
      if (j != i) min_d2 = std::min(min_d2, ps_.displacement(i, j).squaredNorm());
  }
  const double nf = static_cast<double>(std::max<std::size_t>(n_fluid_, 1));
  diag.div_before_l2 = std::sqrt(s_before / nf);
  diag.div_l2 = std::sqrt(s_after / nf);
  diag.div_linf = m_after;
  diag.max_speed = vmax;
  diag.density_error = rho_err;
  diag.min_pair_distance = std::isfinite(min_d2) ? std::sqrt(min_d2) / opt_.dx : kInf;
  diag.kinetic_energy = kinetic_energy();
  if (!(vmax <= opt_.max_speed_factor * std::max(opt_.reference_speed, 0.0)) &&
      opt_.reference_speed > 0.0)
    throw FlowError("step " + std::to_string(step_ + 1) + " (t = " + num(t_ + dt_) +
                    "): max speed " + num(vmax) + " exceeds " + num(opt_.max_speed_factor) +
                    " x the reference speed " + num(opt_.reference_speed) +
                    " the time step was chosen for (CFL limit broken: the flow is unstable)");

  // 6. Advection (fluid only; wall particles never move; Eulerian: none).
  if (opt_.advection == Advection::Lagrangian) {
    for (std::size_t i = 0; i < n_fluid_; ++i) ps_.x[i] += dt_ * v_[i];
    diag.wall_crossings += keep_inside();
  }
  t_ += dt_;
  ++step_;
  diag.t = t_;
  return diag;
}

template <int D>
std::vector<Vec<D>> TimeStepper<D>::sample_velocity(std::span<const Vec<D>> points) const {
  const std::vector<std::uint8_t> all(ps_.size(), 1);
  const PointSampler<D> s(ps_, all, W_, points);
  return s.interpolate(std::span<const Vec<D>>(v_));
}

template class TimeStepper<2>;
template class TimeStepper<3>;

}  // namespace sphv
