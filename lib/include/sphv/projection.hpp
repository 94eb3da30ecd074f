#pragma once
// The pure-SPH Helmholtz–Hodge projection of docs/method.md §4: given w,
// solve A q = b (one row per particle), then v = w - grad q.
//
// A scheme says which formulas write the rows; each row IS its formula,
// made of the per-pair weights w_ij of a formula linear in q_j - q_i
// (formulas/evaluate.hpp, for_each_weight), so "a fluid row times q" and
// "the Laplacian of q" are the same numbers by construction:
//   fluid row:     a_ij = s_i * (Laplacian weight)_ij,   b_i = s_i * (divergence of w)_i
//                  with s_i = rho_i for the thesis's Laplacian (docs/method.md §4), else 1
//   boundary row:  a_ij = (gradient weight)_ij . n_i  (Neumann),  b_i = 0
//   every row:     a_ii = -sum_{j != i} a_ij   (so A 1 = 0)
// The row structure is the neighbour row (i itself included): A shares the
// neighbour list's CSR pattern and is filled in parallel in one pass. Any
// subset of rows can be assembled alone (an MPI rank's own particles): the
// result has those rows, in that order, with global column indices.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sphv/formulas.hpp"
#include "sphv/solvers.hpp"

namespace sphv {

struct ProjectionSystem {
  SparseMatrixR A;
  Eigen::VectorXd b;
};

/// Which formulas write the projection's rows (docs/method.md §4, §7).
struct ProjectionScheme {
  std::string_view name;
  LaplacianFormula fluid_laplacian;     ///< fluid rows: its pair weights
  bool fluid_rows_times_rho;            ///< fluid rows and b_i multiplied by rho_i
  GradientFormula boundary_gradient;    ///< Neumann rows: its pair weights . n_i
  DivergenceFormula rhs_divergence;     ///< b_i on fluid rows
  GradientFormula correction_gradient;  ///< v = w - grad q
};

/// The thesis's system (docs/method.md §4) with the given fluid Laplacian:
/// 'difference' gives rho_i times the thesis's Laplacian and b_i = rho_i
/// (div w)_i; any other Laplacian with pair weights ('brookshaw') its own
/// rows and b_i = (div w)_i. Neumann rows, b and v by DGAF and the difference
/// divergence. Throws std::invalid_argument for a Laplacian without pair
/// weights ('basic': no zero row sum).
ProjectionScheme thesis_scheme(LaplacianFormula laplacian);

/// docs/method.md §7's consistent projection: fluid rows the fm-exact
/// Laplacian (exact for quadratics, not scaled by rho_i), Neumann rows the
/// corrected gradient . n_i, b the corrected divergence on fluid rows, and
/// v = w - (corrected gradient of q). Same sparsity as the thesis's system.
ProjectionScheme consistent_scheme();

/// The schemes `sphv project --scheme` names. Independent of the boundary
/// treatment (the band today): a scheme says which formulas write the rows,
/// the boundary which particles are unknowns.
enum class SchemeKind { Thesis, Consistent };
inline constexpr std::array<SchemeKind, 2> kAllSchemes = {SchemeKind::Thesis, SchemeKind::Consistent};
std::string_view scheme_name(SchemeKind k);  ///< "thesis", "consistent"
std::optional<SchemeKind> parse_scheme(std::string_view s);
/// The scheme of that kind; the thesis's with the given fluid Laplacian
/// (the consistent scheme's Laplacian is always fm-exact).
ProjectionScheme make_scheme(SchemeKind k, LaplacianFormula thesis_laplacian);

/// Assembles A and b (the given rows, all by default). Throws
/// std::invalid_argument when w has the wrong size, a row is not a particle,
/// a boundary row's particle has no unit normal, a neighbour row lacks i
/// itself, or a scheme's formula has no pair weights.
template <int D>
ProjectionSystem assemble_projection(const ProjectionScheme& scheme, const Discretization<D>& d,
                                     std::span<const Vec<D>> w, const RowSelection& rows = {});
template <int D>
ProjectionSystem assemble_projection(LaplacianFormula laplacian, const Discretization<D>& d,
                                     std::span<const Vec<D>> w);

/// Only the matrix (same rules); b is not computed.
template <int D>
SparseMatrixR assemble_projection_matrix(const ProjectionScheme& scheme, const Discretization<D>& d,
                                         const RowSelection& rows = {});
template <int D>
SparseMatrixR assemble_projection_matrix(LaplacianFormula laplacian, const Discretization<D>& d);

/// The right-hand side b alone.
template <int D>
Eigen::VectorXd assemble_projection_rhs(const ProjectionScheme& scheme, const Discretization<D>& d,
                                        std::span<const Vec<D>> w, const RowSelection& rows = {});
template <int D>
Eigen::VectorXd assemble_projection_rhs(LaplacianFormula laplacian, const Discretization<D>& d,
                                        std::span<const Vec<D>> w);

/// When project() also solves the system directly, to report the solver's
/// error against a direct solution (ProjectionResult::direct_check).
enum class DirectCheck {
  Auto,    ///< for iterative solvers, when N <= kDirectCheckMaxUnknowns
  Always,  ///< whatever N and the solver (a direct solver is checked against another one)
  Never,
};
/// Up to this many unknowns a direct least-squares solve (CHOLMOD) is
/// affordable beside the solver's own: a few seconds and ~1 GB at 2e5 in 2D.
inline constexpr std::size_t kDirectCheckMaxUnknowns = 200000;

/// How the boundary enters the system (docs/method.md §4.3, §8.2).
enum class BoundaryTreatment {
  Band,    ///< the thesis's: every particle an unknown, Neumann rows at the band
  Mirror,  ///< band particles mirrored onto the fluid (mirror_boundary.hpp): fluid unknowns only
};
std::string_view boundary_name(BoundaryTreatment b);
std::optional<BoundaryTreatment> parse_boundary(std::string_view s);

struct ProjectionOptions {
  SchemeKind scheme = SchemeKind::Thesis;
  LaplacianFormula laplacian = LaplacianFormula::Difference;  ///< the thesis scheme's fluid rows
  BoundaryTreatment boundary = BoundaryTreatment::Band;
  /// With BoundaryTreatment::Mirror: D coordinates per boundary particle, in
  /// particle order (mirror_points_of(layout), mirror_points_from_normals).
  /// project() refuses the mirror without them.
  std::vector<double> mirror_points;
  std::string solver = "auto";  ///< a name from solver_names()
  SolverOptions solver_options;
  DirectCheck direct_check = DirectCheck::Auto;
  /// Keep A and b in the result (ProjectionResult::system), e.g. to write them.
  bool keep_system = false;
};

/// The solver's q against a direct solution of the same system, both with
/// the fluid mean removed (docs/method.md §8: test the error against a direct
/// solve, never the residual alone).
struct DirectComparison {
  bool done = false;
  std::string reference;    ///< the direct solver used ("cholmod", or "spqr" to check cholmod)
  std::string skipped_why;  ///< when not done
  bool reference_converged = false;
  double max_relative = 0.0;  ///< max_i |q_i - q_direct,i| / max_i |q_direct,i|
  double l2_relative = 0.0;   ///< |q - q_direct|_2 / |q_direct|_2
  double seconds = 0.0;       ///< the reference's setup + solve
};

template <int D>
struct ProjectionResult {
  std::vector<double> q;          ///< zero mean over fluid particles
  std::vector<Vec<D>> grad_q;     ///< the scheme's gradient of q (DGAF; corrected for consistent)
  std::vector<Vec<D>> v;          ///< w - grad q, every particle
  std::vector<double> div_before; ///< the scheme's divergence of w (difference; corrected)
  std::vector<double> div_after;  ///< the scheme's divergence of v
  SolverReport report;            ///< converged flag, iterations, residuals, times
  DirectComparison direct_check;
  std::size_t rows = 0, nonzeros = 0;
  /// The distributed assembly (project's comment): how many ranks shared
  /// the rows, and how many this rank assembled (all of them on one rank).
  int assembly_ranks = 1;
  std::size_t local_rows = 0;
  /// With several ranks: the fraction of A's entries that couple a rank's
  /// row to another rank's unknown (0 on one rank).
  double off_rank_fraction = 0.0;
  double assembly_seconds = 0.0;
  /// The particle index of each unknown (row of A): every particle (band
  /// formulation), the fluid particles with mirrored boundaries.
  std::vector<std::size_t> unknowns;
  /// A and b when ProjectionOptions::keep_system.
  std::optional<ProjectionSystem> system;
  BoundaryTreatment boundary = BoundaryTreatment::Band;
  std::size_t mirror_copies = 0;   ///< band particles copied from a fluid particle (mirror)
  std::size_t mirror_shepard = 0;  ///< band particles with zeroth-order weights (mirror)
};

/// Runs the whole projection: assemble (options.scheme), solve with the named
/// solver, remove the fluid mean of q, compare with a direct solution
/// (options.direct_check), grad q by the scheme's gradient, v = w - grad q,
/// divergences by the scheme's divergence. A solve that does not
/// converge is returned with report.converged == false (the fields are still
/// filled, from the solver's last iterate); callers decide. Throws
/// std::invalid_argument for an unknown solver or bad input. Under MPI every
/// rank calls it with the same particles and gets the same result. With
/// several ranks and a solver that takes distributed rows (the petsc-*
/// solvers, auto; Solver::accepts_row_blocks) each rank assembles only the
/// rows of the unknowns it owns, and the solver works on those rows: the
/// unknowns are numbered along a space-filling curve (spatial_order.hpp)
/// and rank r owns block parallel_row_block(N) of that numbering, a compact
/// region whatever order the particles came in. b and q are gathered whole,
/// and returned in unknown order. The direct check and keep_system gather
/// the rows back into unknown order: one rank's system, entry for entry.
template <int D>
ProjectionResult<D> project(const Discretization<D>& d, std::span<const Vec<D>> w,
                            const ProjectionOptions& options = {});
/// The same with a solver the caller made (options.solver and
/// options.solver_options are then not used): e.g. make_given_solution(q),
/// which scores a q computed elsewhere exactly as sphv's solvers are scored.
template <int D>
ProjectionResult<D> project(const Discretization<D>& d, std::span<const Vec<D>> w,
                            const ProjectionOptions& options, Solver& solver);

/// Subtracts the mean over fluid particles (all particles if there are none).
template <int D>
void remove_fluid_mean(const ParticleSet<D>& ps, std::span<double> q);

}  // namespace sphv
