// Every PETSc solver against a direct solve (cholmod) on the projection's two
// boundary treatments (docs/method.md §8): q, grad q and v to 1e-6 relative
// (max norm) wherever the solver converges, 2D and 3D, both Laplacians.
// Which solvers must converge where is a table: a solver that fails there
// fails the test; one that is not required to converge may fail, but only
// with a status (never a wrong answer reported as converged).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sphv/layout.hpp"
#include "sphv/mirror_boundary.hpp"
#include "sphv/particle_system.hpp"
#include "sphv/projection.hpp"

namespace sphv {
namespace {

/// The accuracy every converged solver must reach against the direct solve.
constexpr double kAgreement = 1e-6;

struct Case {
  const char* name;
  int dim;
  int cells;
  double jitter;
  LaplacianFormula laplacian;
  BoundaryTreatment boundary;
  std::vector<std::string> must_converge;
  /// What `auto` must run once N counts as large (solver_auto.cpp): AMG where
  /// every diagonal outweighs its row's same-sign couplings, else petsc-mumps.
  bool auto_runs_amg;
};

bool have(const std::string& solver) {
  const auto names = solver_names();
  return std::find(names.begin(), names.end(), solver) != names.end();
}

template <int D, class F>
double max_relative(const std::vector<F>& a, const std::vector<F>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if constexpr (std::is_same_v<F, double>) {
      num = std::max(num, std::abs(a[i] - b[i]));
      den = std::max(den, std::abs(b[i]));
    } else {
      num = std::max(num, (a[i] - b[i]).cwiseAbs().maxCoeff());
      den = std::max(den, b[i].cwiseAbs().maxCoeff());
    }
  }
  return num / (den > 0.0 ? den : 1.0);
}

template <int D>
void run_case(const Case& c) {
  LayoutOptions o;
  o.dx = 1.0 / c.cells;
  o.jitter = c.jitter;
  o.seed = 5;
  const double h = 2.0 * o.dx;
  o.band_width = h;
  const Layout<D> layout = build_layout<D>(Box<D>{}, o, Kernel<D>(KernelType::WendlandC2, h));
  const ParticleSystem<D> sys(layout.particles, KernelType::WendlandC2, h);
  const auto& ps = sys.particles();
  std::vector<Vec<D>> w(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Vec<D>& x = ps.x[i];
    w[i][0] = std::sin(3.0 * x[0]) * x[1];
    w[i][1] = std::cos(2.0 * x[1]) + x[0] * x[0];
    if constexpr (D == 3) w[i][2] = x[0] * x[2] - x[1];
  }
  ProjectionOptions po;
  po.laplacian = c.laplacian;
  po.boundary = c.boundary;
  if (c.boundary == BoundaryTreatment::Mirror) po.mirror_points = mirror_points_of(layout);
  po.direct_check = DirectCheck::Never;
  po.solver = "cholmod";
  const auto ref = project(sys.discretization(), std::span<const Vec<D>>(w), po);
  ASSERT_TRUE(ref.report.converged) << c.name;
  // petsc-lsqr is left out: the thesis's Krylov space (cgnr's), thousands of
  // iterations here, and its backward error does not bound q's (solvers_test.cpp).
  for (const std::string s : {"petsc-gmres-hypre", "petsc-gmres-gamg", "petsc-cg-hypre", "petsc-mumps"}) {
    if (!have(s)) GTEST_SKIP() << "built without PETSc";
    po.solver = s;
    const auto r = project(sys.discretization(), std::span<const Vec<D>>(w), po);
    const bool required = std::find(c.must_converge.begin(), c.must_converge.end(), s) !=
                          c.must_converge.end();
    if (required) {
      EXPECT_TRUE(r.report.converged) << c.name << " " << s << ": " << r.report.message;
    }
    ::testing::Test::RecordProperty(s, r.report.converged ? "converged, " + std::to_string(r.report.iterations) + " iterations"
                                         : "not converged: " + std::string(status_name(r.report.status)) +
                                               " " + r.report.backend_reason);
    if (!r.report.converged) continue;  // a status, not an answer
    EXPECT_LE((max_relative<D, double>(r.q, ref.q)), kAgreement) << c.name << " " << s << " q";
    EXPECT_LE((max_relative<D, Vec<D>>(r.grad_q, ref.grad_q)), kAgreement) << c.name << " " << s << " grad q";
    EXPECT_LE((max_relative<D, Vec<D>>(r.v, ref.v)), kAgreement) << c.name << " " << s << " v";
  }
  // auto as it behaves at N > 20 000: the mirror's MLS weights give some rows
  // small positive couplings (not an M-matrix), and AMG is still its choice.
  AutoPolicy large;
  large.direct_unknowns = 10;
  auto solver = make_auto_solver(large);
  const auto a = project(sys.discretization(), std::span<const Vec<D>>(w), po, *solver);
  EXPECT_TRUE(a.report.converged) << c.name << " auto: " << a.report.selection;
  const bool amg = a.report.solver == "petsc-gmres-gamg" || a.report.solver == "petsc-cg-hypre";
  EXPECT_EQ(amg, c.auto_runs_amg) << c.name << " auto: " << a.report.selection;
  EXPECT_EQ(a.report.selection.find("did not converge"), std::string::npos) << c.name << ": " << a.report.selection;
  EXPECT_LE((max_relative<D, double>(a.q, ref.q)), kAgreement) << c.name << " auto q";
}

using B = BoundaryTreatment;
using L = LaplacianFormula;
const std::vector<std::string> kAmgAndDirect = {"petsc-gmres-hypre", "petsc-gmres-gamg", "petsc-mumps"};
const std::vector<std::string> kAll = {"petsc-gmres-hypre", "petsc-gmres-gamg",
                                              "petsc-cg-hypre", "petsc-mumps"};

class MirrorSolvers : public ::testing::TestWithParam<Case> {};

TEST_P(MirrorSolvers, AgreeWithADirectSolve) {
  const Case& c = GetParam();
  if (c.dim == 2) run_case<2>(c);
  else run_case<3>(c);
}

// N <= 2e4 each (2D: 60^2 fluid; 3D: 12^3), h = 2 dx, Wendland C2. Symmetric
// rows (cg): the mirror on a lattice only (one volume; mirror_boundary_test.cpp).
// AMG converges on every mirrored system here, the difference Laplacian's at
// jitter 0.1 too (docs/method.md §8.3 saw it break down at 0.3, where some
// diagonals are 2e-5 to 6e-4 of their rows' same-sign couplings, and auto therefore
// factorises); on the band rows it stops at DIVERGED_ITS (§8.1), which the
// status reports.
INSTANTIATE_TEST_SUITE_P(
    Cases, MirrorSolvers,
    ::testing::Values(
        Case{"mirror_brookshaw_lattice_2d", 2, 60, 0.0, L::Brookshaw, B::Mirror, kAll, true},
        Case{"mirror_brookshaw_jitter_2d", 2, 60, 0.1, L::Brookshaw, B::Mirror, kAmgAndDirect, true},
        Case{"mirror_difference_lattice_2d", 2, 60, 0.0, L::Difference, B::Mirror, kAll, true},
        Case{"mirror_difference_jitter_2d", 2, 60, 0.1, L::Difference, B::Mirror, kAmgAndDirect, true},
        Case{"mirror_difference_jitter03_2d", 2, 60, 0.3, L::Difference, B::Mirror, {"petsc-mumps"}, false},
        Case{"band_brookshaw_jitter_2d", 2, 60, 0.1, L::Brookshaw, B::Band, {"petsc-mumps"}, false},
        Case{"mirror_brookshaw_lattice_3d", 3, 12, 0.0, L::Brookshaw, B::Mirror, kAll, true},
        Case{"mirror_brookshaw_jitter_3d", 3, 12, 0.1, L::Brookshaw, B::Mirror, kAmgAndDirect, true},
        Case{"mirror_difference_jitter_3d", 3, 12, 0.1, L::Difference, B::Mirror, kAmgAndDirect, true},
        Case{"band_brookshaw_jitter_3d", 3, 12, 0.1, L::Brookshaw, B::Band, {"petsc-mumps"}, false}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace sphv
