// The time stepper of method.md §5 (time_stepper.hpp): time-step limits,
// wall (ghost) velocities, a fluid at rest, and the Taylor–Green vortex's
// energy decay against the analytic law.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sphv/time_stepper.hpp"

namespace {
using namespace sphv;
constexpr double kPi = std::numbers::pi;

TEST(TimeStepLimits, AreTheCflAndViscousBounds) {
  const auto l = time_step_limits(0.05, 0.01, 2.0, 0.25, 0.125);
  EXPECT_DOUBLE_EQ(l.cfl, 0.25 * 0.05 / 2.0);
  EXPECT_DOUBLE_EQ(l.viscous, 0.125 * 0.05 * 0.05 / 0.01);
  EXPECT_DOUBLE_EQ(l.limit(), l.cfl);
  EXPECT_DOUBLE_EQ(choose_time_step(std::nullopt, l), l.cfl);
  EXPECT_DOUBLE_EQ(choose_time_step(0.5 * l.cfl, l), 0.5 * l.cfl);
}

TEST(TimeStepLimits, RefusesARequestedStepThatBreaksThem) {
  const auto l = time_step_limits(0.05, 1.0, 1.0);  // viscous limit 3.1e-4 < CFL 0.0125
  try {
    choose_time_step(1e-3, l);
    FAIL() << "a dt above the viscous limit was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("viscous"), std::string::npos) << e.what();
  }
  const auto c = time_step_limits(0.05, 0.0, 1.0);
  try {
    choose_time_step(0.02, c);
    FAIL() << "a dt above the CFL limit was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CFL"), std::string::npos) << e.what();
  }
  EXPECT_THROW(choose_time_step(std::nullopt, time_step_limits(0.05, 0.0, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(choose_time_step(-1.0, l), std::invalid_argument);
}

TEST(TimeStepper, RefusesAStepAboveTheLimitAtConstruction) {
  FlowDomain<2> dom;
  StepperOptions<2> o;
  o.dx = 0.1;
  o.h = 0.3;
  o.dt = 1.0;  // CFL limit 0.025
  EXPECT_THROW(TimeStepper<2>(dom, o, [](const Vec<2>&) { return Vec<2>::Zero().eval(); }),
               std::invalid_argument);
}

// Channel periodic in x, no-slip walls at y = 0 (at rest) and y = 1 (moving
// with U = 1): Couette flow u = y is linear, so the linear-MLS mirror rule
// must reproduce its extension u_b = y_b on every band particle exactly.
TEST(TimeStepper, NoSlipGhostsExtendALinearWallProfileExactly) {
  FlowDomain<2> dom;
  dom.periodic = {true, false};
  dom.wall_velocity[3] = Vec<2>(1.0, 0.0);
  StepperOptions<2> o;
  o.dx = 0.1;
  o.h = 0.3;
  TimeStepper<2> ts(dom, o, [](const Vec<2>& x) { return Vec<2>(x[1], 0.0); });
  const auto& ps = ts.particles();
  std::size_t checked = 0;
  for (std::size_t i = ts.fluid_count(); i < ps.size(); ++i) {
    EXPECT_NEAR(ts.velocity()[i][0], ps.x[i][1], 1e-12) << "band particle at y = " << ps.x[i][1];
    EXPECT_NEAR(ts.velocity()[i][1], 0.0, 1e-12);
    ++checked;
  }
  EXPECT_EQ(checked, 2u * 3u * 10u);  // 3 layers (h = 3 dx) on two walls, 10 columns
}

// A free-slip wall reflects the normal component and keeps the tangential one.
TEST(TimeStepper, FreeSlipGhostsReflectTheNormalComponent) {
  FlowDomain<2> dom;
  dom.periodic = {true, false};
  dom.wall = {WallCondition::FreeSlip, WallCondition::FreeSlip, WallCondition::FreeSlip,
              WallCondition::FreeSlip};
  StepperOptions<2> o;
  o.dx = 0.1;
  o.h = 0.3;
  // u = (1, y - 1/2): tangential 1 everywhere; the normal part is odd about y = 0 and 1
  // only after reflection: ghost = (1, -(y_m - 1/2)) with y_m the mirror's y.
  TimeStepper<2> ts(dom, o, [](const Vec<2>& x) { return Vec<2>(1.0, x[1] - 0.5); });
  const auto& ps = ts.particles();
  for (std::size_t i = ts.fluid_count(); i < ps.size(); ++i) {
    const double y = ps.x[i][1];
    const double ym = y < 0.0 ? -y : 2.0 - y;
    EXPECT_NEAR(ts.velocity()[i][0], 1.0, 1e-12);
    EXPECT_NEAR(ts.velocity()[i][1], -(ym - 0.5), 1e-12) << "y = " << y;
  }
}

// A closed box at rest with no force stays exactly at rest (b = 0 every step).
TEST(TimeStepper, FluidAtRestStaysAtRest) {
  for (Advection adv : {Advection::Lagrangian, Advection::Eulerian}) {
    FlowDomain<2> dom;
    StepperOptions<2> o;
    o.dx = 0.1;
    o.h = 0.3;
    o.advection = adv;
    TimeStepper<2> ts(dom, o, [](const Vec<2>&) { return Vec<2>::Zero().eval(); });
    for (int k = 0; k < 3; ++k) {
      const auto d = ts.step();
      EXPECT_EQ(d.kinetic_energy, 0.0);
      EXPECT_NEAR(d.min_pair_distance, 1.0, 1e-12);
    }
  }
}

// Taylor–Green vortex u = (-cos 2πx sin 2πy, sin 2πx cos 2πy) on the periodic
// unit square: each component is an eigenfunction of the Laplacian with
// eigenvalue -8π², the nonlinear term is a gradient, so E(t) = E0 exp(-16π²νt).
double taylor_green_energy_error(int n, double t_end) {
  FlowDomain<2> dom;
  dom.periodic = {true, true};
  StepperOptions<2> o;
  o.dx = 1.0 / n;
  o.h = 3.0 * o.dx;
  o.nu = 0.01;  // Re = U L / nu = 100
  o.advection = Advection::Eulerian;
  o.viscous_laplacian = LaplacianFormula::Brookshaw;
  o.projection.laplacian = LaplacianFormula::Brookshaw;
  o.projection.solver = "cholmod";
  TimeStepper<2> ts(dom, o, [](const Vec<2>& x) {
    return Vec<2>(-std::cos(2 * kPi * x[0]) * std::sin(2 * kPi * x[1]),
                  std::sin(2 * kPi * x[0]) * std::cos(2 * kPi * x[1]));
  });
  const double E0 = ts.kinetic_energy();
  EXPECT_NEAR(E0, 0.25, 1e-12);  // (1/2) * mean(|u|^2) = 1/4 on the lattice (exact quadrature)
  double worst = 0.0;
  while (ts.time() + 0.5 * ts.dt() < t_end) {
    const auto d = ts.step();
    worst = std::max(worst, std::abs(d.kinetic_energy / E0 / std::exp(-16 * kPi * kPi * o.nu * d.t) - 1.0));
  }
  return worst;
}

TEST(TimeStepper, TaylorGreenEnergyFollowsTheAnalyticDecayAndConverges) {
  // t = 0.5: E falls to 45% of E0. Tolerance: the energy error of a
  // second-order-in-space scheme at n = 16, h = 3 dx is a few per cent
  // (measured 2.4%; README "Flows"); 5% is the claim. Refining must reduce it.
  const double e16 = taylor_green_energy_error(16, 0.5);
  const double e32 = taylor_green_energy_error(32, 0.5);
  EXPECT_LT(e16, 0.05);
  EXPECT_LT(e32, e16);
}

}  // namespace
