// Flows with known answers (harness/flow_problems.hpp): the exact solutions
// themselves (checked against their PDEs, independently of the code that
// uses them), the Ghia tables, and short runs against those answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "harness/case.hpp"
#include "harness/flow_problems.hpp"

namespace {
using namespace sphv;
using namespace sphv::flow;

// u(y, t) of Morris et al. must solve u_t = F + nu u_yy with u(0) = u(1) = 0
// and u(y, 0) = 0: checked by central differences, not by re-deriving the series.
TEST(PoiseuilleSeries, SolvesTheStartUpProblem) {
  const double F = 0.8, nu = 0.1, e = 1e-4;
  for (double t : {0.05, 0.3, 2.0})
    for (double y : {0.1, 0.37, 0.5, 0.8}) {
      const double ut = (poiseuille_velocity(y, t + e, F, nu) - poiseuille_velocity(y, t - e, F, nu)) / (2 * e);
      const double uyy = (poiseuille_velocity(y + e, t, F, nu) - 2 * poiseuille_velocity(y, t, F, nu) +
                          poiseuille_velocity(y - e, t, F, nu)) / (e * e);
      EXPECT_NEAR(ut, F + nu * uyy, 1e-3) << "y " << y << " t " << t;
    }
  for (double y : {0.0, 1.0}) EXPECT_NEAR(poiseuille_velocity(y, 0.7, F, nu), 0.0, 1e-12);
  for (double y : {0.2, 0.5}) {
    EXPECT_NEAR(poiseuille_velocity(y, 0.0, F, nu), 0.0, 1e-6);  // series truncation
    EXPECT_NEAR(poiseuille_velocity(y, 1e3, F, nu), F / (2 * nu) * y * (1 - y), 1e-12);
  }
}

TEST(GhiaTables, AreReadWithTheirPublishedEndPoints) {
  const Profile u = read_profile(ghia_file("u"));
  const Profile v = read_profile(ghia_file("v"));
  ASSERT_EQ(u.coord.size(), 17u);
  ASSERT_EQ(v.coord.size(), 17u);
  EXPECT_DOUBLE_EQ(u.coord.front(), 1.0);
  EXPECT_DOUBLE_EQ(u.value.front(), 1.0);  // the lid
  EXPECT_DOUBLE_EQ(u.value.back(), 0.0);   // the bottom wall
  const Deviation d = deviation({1.0, 2.0, 3.0}, {1.0, 2.0, 5.0});
  EXPECT_DOUBLE_EQ(d.max, 2.0);
  EXPECT_DOUBLE_EQ(d.rms, std::sqrt(4.0 / 3.0));
}

TEST(FlowSettings, RefuseUnknownProblemsAndBadNumbers) {
  EXPECT_THROW(default_settings("channel"), std::invalid_argument);
  FlowSettings s = default_settings("cavity");
  s.re = -1;
  EXPECT_THROW(make_problem(s), std::invalid_argument);
  s = default_settings("cavity");
  s.dt = 1.0;  // far above the CFL limit 0.25 dx
  const auto p = make_problem(s);
  EXPECT_THROW(TimeStepper<2>(p.domain, p.options, p.u0), std::invalid_argument);
}

// Poiseuille flow from rest at Re = 10 (u_max = 1), n = 10, to t = 5 (nu t = 0.5:
// within 0.7% of steady). Profiles at five times against the series.
TEST(PoiseuilleRun, MatchesTheSeriesSolution) {
  FlowSettings s = default_settings("poiseuille");
  s.n = 10;
  // The thesis's difference Laplacian for viscosity: second order on these
  // lattices; measured 0.25% at n = 20. Bound 1% of u_max.
  s.viscous_laplacian = LaplacianFormula::Difference;
  const FlowResult diff = run_flow(s);
  ASSERT_TRUE(diff.failure.empty()) << diff.failure;
  EXPECT_LT(diff.metrics.at("profile_rms_worst"), 0.01);
  // Brookshaw's Laplacian with eta^2 = 0.01 h^2 (h the support) gives 3.78
  // instead of 4 for x^2 + y^2 on a lattice with h = 3 dx (sphv eval, README
  // "Flows"): 5.5% too little viscosity, so the steady profile is up to ~5%
  // high. Bound 5%, and strictly worse than the difference Laplacian.
  s.viscous_laplacian = LaplacianFormula::Brookshaw;
  const FlowResult brook = run_flow(s);
  ASSERT_TRUE(brook.failure.empty()) << brook.failure;
  EXPECT_LT(brook.metrics.at("profile_rms_worst"), 0.05);
  EXPECT_GT(brook.metrics.at("profile_rms_worst"), diff.metrics.at("profile_rms_worst"));
}

// A short cavity run reaches the lid's speed near the lid and circulates.
TEST(CavityRun, WritesCentrelinesThatStartToCirculate) {
  FlowSettings s = default_settings("cavity");
  s.n = 20;
  s.t_end = 1.0;
  const FlowResult r = run_flow(s);
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  const auto& u = r.tables.at("centreline_u").second;
  ASSERT_EQ(u.size(), 101u);
  EXPECT_NEAR(u.back()[1], 1.0, 0.05);   // y = 1: the lid (no-slip ghosts give ~U)
  EXPECT_NEAR(u.front()[1], 0.0, 0.05);  // y = 0: the bottom wall
  EXPECT_LT(u[50][1], 0.0);              // return flow below the lid-driven vortex
}

TEST(FlowCaseKind, IsRegisteredAndRefusesUnknownVariants) {
  const auto& kind = harness::find_case_kind("flow");
  harness::CaseSpec c;
  c.kind = "flow";
  c.op = "flow";
  c.field = "cavity";
  c.formula = "eulerian-brookshaw";
  EXPECT_NO_THROW(kind.validate(c));
  c.formula = "magic";
  EXPECT_THROW(kind.validate(c), std::invalid_argument);
  c.formula = "thesis";
  c.field = "nothing";
  EXPECT_THROW(kind.validate(c), std::invalid_argument);
  EXPECT_EQ(kind.all_formulas("flow").size(), 5u);
}

}  // namespace
