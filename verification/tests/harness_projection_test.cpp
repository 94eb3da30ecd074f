// The projection case kind's q_vs_direct rows (projection_cases.cpp): an
// iterative solver's q against the direct least-squares q of the same system.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "harness/case.hpp"
#include "harness/runner.hpp"
#include "sphv/projection.hpp"
#include "sphv/thesis_case.hpp"

namespace sphv::harness {
namespace {

/// The thesis's case on a 16-cell lattice with its band, at the thesis's h/dx.
/// (Strings are moved in: GCC 12's -Wrestrict misfires on assigning string
/// literals here at -O3, its bug 105329.)
CaseSpec thesis_case_with(std::string formula) {
  CaseSpec c;
  c.study = std::string("t");
  c.kind = std::string("projection");
  c.op = std::string("projection");
  c.formula = std::move(formula);
  c.kernel = thesis_case::kKernel;
  c.field = std::string("thesis-block");
  c.field_expr = std::string("0;0");
  c.layout.name = std::string("lattice");
  c.layout.band = true;
  c.path.name = std::string("fixed-ratio");
  c.path.ratio = thesis_case::kSupportOverSpacing;
  c.path.cells = {16};
  return c;
}

std::vector<ResultRow> run_case(const CaseSpec& c, const LevelGeometry<2>& g) {
  return find_case_kind("projection").run2(c, g);
}

const ResultRow* find_row(const std::vector<ResultRow>& rows, const std::string& field,
                          const std::string& region, const std::string& norm) {
  for (const auto& r : rows)
    if (r.field == field && r.region == region && r.norm == norm) return &r;
  return nullptr;
}

TEST(ProjectionCases, IterativeSolverScoresItsErrorAgainstTheDirectSolution) {
  const CaseSpec c = thesis_case_with("difference+cgnr");
  const LevelGeometry<2> g(c.layout, level_of(c.path, 0), c.kernel);
  const auto rows = run_case(c, g);
  const ResultRow* linf = find_row(rows, "thesis-block:q_vs_direct", "all", "linf");
  ASSERT_NE(linf, nullptr) << "no q_vs_direct row for an iterative solver";

  // Independently: both solves through the library, the largest difference
  // of q over the fluid particles (both q have their fluid mean removed).
  const std::vector<Vec<2>> w = thesis_case::velocity(g.ps);
  ProjectionOptions opt;
  opt.laplacian = LaplacianFormula::Difference;
  opt.solver = "cgnr";
  opt.solver_options.tolerance = 1e-15;  // the study's cgnr tolerance (projection_cases.cpp)
  opt.direct_check = DirectCheck::Never;
  const auto it = project(g.disc, std::span<const Vec<2>>(w), opt);
  opt.solver = "spqr";
  opt.solver_options = SolverOptions{};
  const auto direct = project(g.disc, std::span<const Vec<2>>(w), opt);
  ASSERT_TRUE(it.report.converged);
  ASSERT_TRUE(direct.report.converged);
  double max_diff = 0.0;
  for (std::size_t i = 0; i < g.ps.size(); ++i)
    if (g.ps.kind[i] == Kind::Fluid) max_diff = std::max(max_diff, std::abs(it.q[i] - direct.q[i]));
  EXPECT_EQ(linf->error, max_diff);
  // cgnr at 1e-15 is close to, but not at, the least-squares solution
  // (README: 2e-7 relative on the thesis's case); q is O(0.1) here.
  EXPECT_GT(linf->error, 0.0);
  EXPECT_LT(linf->error, 1e-4);
}

TEST(ProjectionCases, ALooserToleranceShowsInQVsDirect) {
  CaseSpec tight = thesis_case_with("difference+cgnr");
  CaseSpec loose = tight;
  loose.params["tolerance"] = 1e-6;
  const LevelGeometry<2> g(tight.layout, level_of(tight.path, 0), tight.kernel);
  const ResultRow* a = nullptr;
  const ResultRow* b = nullptr;
  const auto rows_tight = run_case(tight, g);
  const auto rows_loose = run_case(loose, g);
  a = find_row(rows_tight, "thesis-block:q_vs_direct", "all", "l2");
  b = find_row(rows_loose, "thesis-block:q_vs_direct", "all", "l2");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  // A backward error of 1e-6 instead of 1e-15 leaves q much farther from
  // the solution: the row measures the solver, not the discretisation.
  EXPECT_GT(b->error, 100.0 * a->error);
}

TEST(ProjectionCases, DirectSolverHasNoQVsDirectRow) {
  const CaseSpec c = thesis_case_with("difference+cholmod");
  const LevelGeometry<2> g(c.layout, level_of(c.path, 0), c.kernel);
  const auto rows = run_case(c, g);
  EXPECT_FALSE(rows.empty());
  for (const auto& r : rows) EXPECT_EQ(r.field.find("q_vs_direct"), std::string::npos) << r.field;
}

}  // namespace
}  // namespace sphv::harness
