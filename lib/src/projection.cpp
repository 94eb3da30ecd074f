// Assembly of the projection system and the whole projection (docs/method.md §4).
#include "sphv/projection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "sphv/formulas/evaluate.hpp"
#include "sphv/mirror_boundary.hpp"
#include "sphv/operators.hpp"
#include "sphv/parallel.hpp"
#include "sphv/particle_io.hpp"
#include "sphv/spatial_order.hpp"

namespace sphv {

namespace {

template <class Id>
std::string names_with_weights() {
  std::string out;
  for (Id f : RegistryOf<Id>::type::ids)
    if (has_pair_weights(f)) out += (out.empty() ? "'" : "', '") + std::string(formula_name(f));
  return out + "'";
}

void check_scheme(const ProjectionScheme& s) {
  if (!has_pair_weights(s.fluid_laplacian))
    throw std::invalid_argument(
        "the projection needs a Laplacian written as sum_j c_ij (q_j - q_i) (rows sum to "
        "zero): " + names_with_weights<LaplacianFormula>() + ", not '" +
        std::string(formula_name(s.fluid_laplacian)) + "'");
  if (!has_pair_weights(s.boundary_gradient))
    throw std::invalid_argument(
        "the projection's Neumann rows need a gradient written as sum_j w_ij (q_j - q_i): " +
        names_with_weights<GradientFormula>() + ", not '" +
        std::string(formula_name(s.boundary_gradient)) + "'");
}

template <int D>
void check_normals(const ParticleSet<D>& ps, const RowSelection& rows) {
  for (std::size_t k = 0; k < rows.size(ps.size()); ++k) {
    const std::size_t i = rows(k);
    if (!ps.is_fluid(i) && !(std::abs(ps.normal[i].norm() - 1.0) <= kUnitNormalTolerance))
      throw std::invalid_argument("boundary particle " + std::to_string(i) +
                                  " has no outward unit normal (|n| = " +
                                  std::to_string(ps.normal[i].norm()) + ")");
  }
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

using SI = SparseMatrixR::StorageIndex;

/// Row k of A: particle i's neighbour row, its entries the weights of the
/// fluid Laplacian L (times rho_i if asked) or, for a boundary particle, the
/// weights of the gradient G dotted with n_i; a_ii = -sum_{j != i} a_ij.
/// Writes entries from position `first`; returns false if i is not in its own row.
template <class L, class G, bool Wrap, int D, class K>
bool fill_row(const formula::View<D>& v, const K& W, bool times_rho, std::size_t i,
              std::uint64_t first, SI* inner, double* val) {
  const auto& ps = v.ps;
  const std::int64_t shift = static_cast<std::int64_t>(first) - static_cast<std::int64_t>(v.nl.offsets[i]);
  double sum = 0.0;
  auto put = [&](std::uint64_t k, std::size_t j, double a) {
    inner[k + shift] = static_cast<SI>(j);
    val[k + shift] = a;
    sum += a;
  };
  std::uint64_t self;
  if (ps.is_fluid(i)) {
    // docs/method.md §4: the thesis's fluid rows are rho_i times its Laplacian.
    const double rho_i = ps.rho[i];
    self = formula::for_each_weight<L, Wrap>(v, W, i, [&](std::uint64_t k, std::size_t j, double w) {
      put(k, j, times_rho ? rho_i * w : w);
    });
  } else {
    const Vec<D>& n = ps.normal[i];
    self = formula::for_each_weight<G, Wrap>(v, W, i, [&](std::uint64_t k, std::size_t j, const Vec<D>& w) {
      put(k, j, w.dot(n));
    });
  }
  if (self == v.nl.offsets[i + 1]) return false;
  inner[self + shift] = static_cast<SI>(i);
  val[self + shift] = -sum;  // every row sums to zero
  return true;
}

/// Runs fn.template operator()<L, G>() with the descriptors of the scheme's
/// fluid Laplacian and Neumann gradient (both with pair weights).
template <int D, class Fn>
void with_row_formulas(const ProjectionScheme& s, Fn&& fn) {
  using P = formula::Pair<D, Kernel<D>>;
  LaplacianFormulas::visit<D>(s.fluid_laplacian, [&]<class L>() {
    GradientFormulas::visit<D>(s.boundary_gradient, [&]<class G>() {
      if constexpr (formula::kLinear<L, P> && formula::kLinear<G, P>) fn.template operator()<L, G>();
    });
  });
}

}  // namespace

ProjectionScheme thesis_scheme(LaplacianFormula laplacian) {
  const ProjectionScheme s{"thesis", laplacian, laplacian == LaplacianFormula::Difference,
                           GradientFormula::Difference, DivergenceFormula::Difference,
                           GradientFormula::Difference};
  check_scheme(s);
  return s;
}

ProjectionScheme consistent_scheme() {
  const ProjectionScheme s{"consistent", LaplacianFormula::FmExact, false, GradientFormula::Corrected,
                           DivergenceFormula::Corrected, GradientFormula::Corrected};
  check_scheme(s);
  return s;
}

std::string_view scheme_name(SchemeKind k) { return k == SchemeKind::Thesis ? "thesis" : "consistent"; }

std::optional<SchemeKind> parse_scheme(std::string_view s) {
  for (SchemeKind k : kAllSchemes)
    if (scheme_name(k) == s) return k;
  return std::nullopt;
}

ProjectionScheme make_scheme(SchemeKind k, LaplacianFormula thesis_laplacian) {
  return k == SchemeKind::Thesis ? thesis_scheme(thesis_laplacian) : consistent_scheme();
}

template <int D>
SparseMatrixR assemble_projection_matrix(const ProjectionScheme& scheme, const Discretization<D>& d,
                                         const RowSelection& rows) {
  check_scheme(scheme);
  const auto& ps = d.ps;
  const auto& nl = d.nl;
  const std::size_t n = ps.size();
  rows.check(n);
  check_normals(ps, rows);
  const std::size_t m = rows.size(n);

  // Row k takes particle rows(k)'s neighbour row as its pattern: its column
  // indices are the (sorted, global) neighbours of i, i itself included.
  std::vector<std::uint64_t> first(m + 1, 0);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = rows(k);
    first[k + 1] = first[k] + (nl.offsets[i + 1] - nl.offsets[i]);
  }
  if (first[m] > static_cast<std::uint64_t>(std::numeric_limits<SI>::max()))
    throw std::invalid_argument("the projection matrix would have " + std::to_string(first[m]) +
                                " non-zeros, more than its index type addresses");
  SparseMatrixR A(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
  A.resizeNonZeros(static_cast<Eigen::Index>(first[m]));
  SI* outer = A.outerIndexPtr();
  for (std::size_t k = 0; k <= m; ++k) outer[k] = static_cast<SI>(first[k]);

  const formula::View<D> v = formula::view_of(d);
  long missing_diagonal = -1;
  SI* inner = A.innerIndexPtr();
  double* val = A.valuePtr();
  with_row_formulas<D>(scheme, [&]<class L, class G>() {
    formula::visit_loop(ps, d.W, [&]<bool Wrap>(const auto& K) {
#pragma omp parallel for schedule(static)
      for (std::size_t k = 0; k < m; ++k) {
        const std::size_t i = rows(k);
        if (!fill_row<L, G, Wrap>(v, K, scheme.fluid_rows_times_rho, i, first[k], inner, val)) {
#pragma omp critical(sphv_projection_missing_diagonal)
          missing_diagonal = static_cast<long>(i);
        }
      }
    });
  });
  if (missing_diagonal >= 0)
    throw std::invalid_argument("neighbour row " + std::to_string(missing_diagonal) +
                                " does not contain the particle itself");
  return A;
}

template <int D>
Eigen::VectorXd assemble_projection_rhs(const ProjectionScheme& scheme, const Discretization<D>& d,
                                        std::span<const Vec<D>> w, const RowSelection& rows) {
  check_scheme(scheme);
  const auto div = divergence(scheme.rhs_divergence, d, w, rows);  // checks the sizes
  Eigen::VectorXd b(static_cast<Eigen::Index>(div.size()));
  for (std::size_t k = 0; k < div.size(); ++k) {
    const std::size_t i = rows(k);
    const double s = scheme.fluid_rows_times_rho ? d.ps.rho[i] * div[k] : div[k];
    b[static_cast<Eigen::Index>(k)] = d.ps.is_fluid(i) ? s : 0.0;
  }
  return b;
}

template <int D>
ProjectionSystem assemble_projection(const ProjectionScheme& scheme, const Discretization<D>& d,
                                     std::span<const Vec<D>> w, const RowSelection& rows) {
  return {assemble_projection_matrix(scheme, d, rows), assemble_projection_rhs(scheme, d, w, rows)};
}

template <int D>
SparseMatrixR assemble_projection_matrix(LaplacianFormula lap, const Discretization<D>& d) {
  return assemble_projection_matrix(thesis_scheme(lap), d);
}

template <int D>
Eigen::VectorXd assemble_projection_rhs(LaplacianFormula lap, const Discretization<D>& d,
                                        std::span<const Vec<D>> w) {
  return assemble_projection_rhs(thesis_scheme(lap), d, w);
}

template <int D>
ProjectionSystem assemble_projection(LaplacianFormula lap, const Discretization<D>& d,
                                     std::span<const Vec<D>> w) {
  return assemble_projection(thesis_scheme(lap), d, w);
}

template <int D>
void remove_fluid_mean(const ParticleSet<D>& ps, std::span<double> q) {
  double s = 0.0;
  std::size_t c = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (ps.is_fluid(i)) {
      s += q[i];
      ++c;
    }
  if (c == 0) {
    for (double x : q) s += x;
    c = q.size();
  }
  if (c == 0) return;
  const double mean = s / static_cast<double>(c);
  for (double& x : q) x -= mean;
}

namespace {

/// q - (fluid mean of q), as an Eigen vector.
template <int D>
Eigen::VectorXd without_fluid_mean(const ParticleSet<D>& ps, const Eigen::VectorXd& q) {
  std::vector<double> v(q.data(), q.data() + q.size());
  if (v.size() == ps.size()) {
    remove_fluid_mean(ps, std::span<double>(v));
  } else {  // mirrored boundary: every unknown is a fluid particle
    double s = 0.0;
    for (double x : v) s += x;
    for (double& x : v) x -= v.empty() ? 0.0 : s / static_cast<double>(v.size());
  }
  return Eigen::Map<const Eigen::VectorXd>(v.data(), q.size());
}

/// The solver's q (fluid mean removed) against a direct least-squares
/// solution of the same system (ProjectionOptions::direct_check). q is in
/// unknown order; whole() gives the whole system in unknown order (gathered
/// from the ranks only when the check runs).
template <int D>
DirectComparison compare_with_direct(const ParticleSet<D>& ps, std::size_t n,
                                     const std::function<const ProjectionSystem&()>& whole,
                                     const Eigen::VectorXd& q, const ProjectionOptions& opt,
                                     const std::string& solver_used) {
  DirectComparison c;
  const bool direct = is_direct_solver(solver_used);
  if (opt.direct_check == DirectCheck::Never) {
    c.skipped_why = "not requested";
    return c;
  }
  if (opt.direct_check == DirectCheck::Auto && direct) {
    c.skipped_why = solver_used + " is a direct solver";
    return c;
  }
  if (opt.direct_check == DirectCheck::Auto && n > kDirectCheckMaxUnknowns) {
    c.skipped_why = std::to_string(n) + " unknowns > " + std::to_string(kDirectCheckMaxUnknowns) +
                    " (a direct solve is not affordable)";
    return c;
  }
  c.reference = solver_used == "cholmod" ? "spqr" : "cholmod";
  SolverOptions so;  // the reference's own default tolerance
  auto ref = make_solver(c.reference, so);
  const ProjectionSystem& sys = whole();
  ref->compute(sys.A);
  const Eigen::VectorXd qd = without_fluid_mean(ps, ref->solve(sys.b));
  c.reference_converged = ref->report().converged;
  c.seconds = ref->report().setup_seconds + ref->report().solve_seconds;
  const Eigen::VectorXd qs = without_fluid_mean(ps, q);
  const double dmax = qd.cwiseAbs().maxCoeff(), dl2 = qd.norm();
  c.max_relative = (qs - qd).cwiseAbs().maxCoeff() / (dmax > 0.0 ? dmax : 1.0);
  c.l2_relative = (qs - qd).norm() / (dl2 > 0.0 ? dl2 : 1.0);
  c.done = true;
  return c;
}

/// The solver's numbering of the unknowns on several ranks: the unknowns in
/// spatial order (spatial_order.hpp), so that each rank's contiguous block
/// is a compact region whatever the particles' order. On one rank (or when
/// not distributing) it is the identity and `order` is empty.
struct Numbering {
  std::vector<std::size_t> order;   ///< position p -> unknown k
  std::vector<std::size_t> position;  ///< unknown k -> position p
  bool identity() const { return order.empty(); }
};

/// `A` with row r taken from row row_from[r] (empty: r) and column c renamed
/// column_to[c], each row's entries sorted by their new column. The values
/// are moved, never recomputed: renumbering there and back gives A bit for bit.
SparseMatrixR renumbered(const SparseMatrixR& A, std::span<const std::size_t> row_from,
                         std::span<const std::size_t> column_to) {
  const Eigen::Index m = A.rows();
  SparseMatrixR out(m, A.cols());
  out.resizeNonZeros(A.nonZeros());
  SI* outer = out.outerIndexPtr();
  outer[0] = 0;
  auto from = [&](Eigen::Index r) {
    return row_from.empty() ? r : static_cast<Eigen::Index>(row_from[static_cast<std::size_t>(r)]);
  };
  for (Eigen::Index r = 0; r < m; ++r) {
    const Eigen::Index o = from(r);
    outer[r + 1] = outer[r] + (A.outerIndexPtr()[o + 1] - A.outerIndexPtr()[o]);
  }
#pragma omp parallel for schedule(static)
  for (Eigen::Index r = 0; r < m; ++r) {
    const Eigen::Index o = from(r);
    std::vector<std::pair<SI, double>> row;
    for (SparseMatrixR::InnerIterator it(A, o); it; ++it)
      row.emplace_back(static_cast<SI>(column_to[static_cast<std::size_t>(it.col())]), it.value());
    std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t e = 0; e < row.size(); ++e) {
      out.innerIndexPtr()[outer[r] + static_cast<SI>(e)] = row[e].first;
      out.valuePtr()[outer[r] + static_cast<SI>(e)] = row[e].second;
    }
  }
  return out;
}

/// The whole system in unknown order from the ranks' rows in the solver's
/// numbering: what one rank assembles, entry for entry.
ProjectionSystem whole_in_unknown_order(const ProjectionSystem& sys, const Numbering& num) {
  const SparseMatrixR gathered = gather_rows(sys.A);
  if (num.identity()) return {gathered, sys.b};
  ProjectionSystem whole{renumbered(gathered, num.position, num.order), Eigen::VectorXd(sys.b.size())};
  for (std::size_t k = 0; k < num.position.size(); ++k)
    whole.b[static_cast<Eigen::Index>(k)] = sys.b[static_cast<Eigen::Index>(num.position[k])];
  return whole;
}

/// The system of the chosen boundary treatment (ProjectionOptions::boundary)
/// for the scheme's rows: all of them in unknown order, or (distribute, on
/// several ranks) this rank's block of the spatial numbering `num`, with b
/// gathered whole in that numbering. Fills the result's unknowns, sizes and
/// mirror counts (res.assembly_ranks > 1 when distributed); returns the
/// solver's index of the first row.
template <int D>
std::size_t assemble_for_boundary(const ProjectionScheme& scheme, const Discretization<D>& d,
                                  std::span<const Vec<D>> w, const ProjectionOptions& opt, bool distribute,
                                  std::optional<MirrorMap>& mirror, ProjectionResult<D>& res,
                                  ProjectionSystem& sys, Numbering& num) {
  if (opt.boundary == BoundaryTreatment::Mirror) {
    if (opt.mirror_points.empty() && d.ps.count(Kind::Boundary) > 0)
      throw std::invalid_argument(
          "the mirrored boundary needs the mirror point of every boundary particle "
          "(ProjectionOptions::mirror_points: mirror_points_of(layout) or "
          "mirror_points_from_normals(particles, box))");
    mirror = build_mirror_map(d, std::span<const double>(opt.mirror_points));
    res.unknowns.assign(mirror->fluid.begin(), mirror->fluid.end());
    res.mirror_copies = mirror->copies;
    res.mirror_shepard = mirror->shepard_fallbacks;
  } else {
    res.unknowns.resize(d.ps.size());
    for (std::size_t i = 0; i < res.unknowns.size(); ++i) res.unknowns[i] = i;  // every particle
  }
  const std::size_t n = res.unknowns.size();
  distribute = distribute && n >= static_cast<std::size_t>(parallel_size());  // every rank a row
  const RowBlock block = distribute ? parallel_row_block(n) : RowBlock{0, n, n};
  std::vector<Index> mine;  // this rank's unknowns, in the solver's order
  if (distribute) {
    std::vector<Vec<D>> at(n);
    for (std::size_t k = 0; k < n; ++k) at[k] = d.ps.x[res.unknowns[k]];
    num.order = spatial_order(std::span<const Vec<D>>(at), d.W.h());
    num.position.resize(n);
    for (std::size_t p = 0; p < n; ++p) num.position[num.order[p]] = p;
    for (std::size_t p = block.first; p < block.first + block.count; ++p)
      mine.push_back(static_cast<Index>(num.order[p]));
  }
  if (mirror)
    sys = distribute ? assemble_mirrored_projection(scheme, d, w, *mirror, std::span<const Index>(mine))
                     : assemble_mirrored_projection(scheme, d, w, *mirror);
  else  // the band: unknown k is particle k
    sys = assemble_projection(scheme, d, w, distribute ? RowSelection(mine) : RowSelection{});
  res.rows = n;
  res.local_rows = block.count;
  double nonzeros = static_cast<double>(sys.A.nonZeros());
  if (distribute) {
    sys.A = renumbered(sys.A, {}, num.position);
    res.assembly_ranks = parallel_size();
    double off_rank = 0.0;  // entries coupling to another rank's unknowns
    for (Eigen::Index e = 0; e < sys.A.nonZeros(); ++e) {
      const auto c = static_cast<std::size_t>(sys.A.innerIndexPtr()[e]);
      off_rank += c < block.first || c >= block.first + block.count ? 1.0 : 0.0;
    }
    double counts[] = {nonzeros, off_rank};
    sum_over_ranks(counts);
    nonzeros = counts[0];
    res.off_rank_fraction = counts[0] > 0.0 ? counts[1] / counts[0] : 0.0;
    sys.b = gather_blocks(sys.b);
  }
  res.nonzeros = static_cast<std::size_t>(nonzeros);
  return block.first;
}

}  // namespace

std::string_view boundary_name(BoundaryTreatment b) {
  return b == BoundaryTreatment::Mirror ? "mirror" : "band";
}

std::optional<BoundaryTreatment> parse_boundary(std::string_view s) {
  if (s == "band") return BoundaryTreatment::Band;
  if (s == "mirror") return BoundaryTreatment::Mirror;
  return std::nullopt;
}

template <int D>
ProjectionResult<D> project(const Discretization<D>& d, std::span<const Vec<D>> w,
                            const ProjectionOptions& opt) {
  auto solver = make_solver(opt.solver, opt.solver_options);  // unknown name: throws first
  return project(d, w, opt, *solver);
}

template <int D>
ProjectionResult<D> project(const Discretization<D>& d, std::span<const Vec<D>> w,
                            const ProjectionOptions& opt, Solver& solver) {
  const auto t0 = std::chrono::steady_clock::now();
  const ProjectionScheme scheme = make_scheme(opt.scheme, opt.laplacian);
  ProjectionResult<D> res;
  res.boundary = opt.boundary;
  std::optional<MirrorMap> mirror;
  ProjectionSystem sys;
  Numbering num;
  const bool may_distribute = parallel_size() > 1 && solver.accepts_row_blocks();
  const std::size_t first = assemble_for_boundary(scheme, d, w, opt, may_distribute, mirror, res, sys, num);
  res.assembly_seconds = seconds_since(t0);

  solver.compute_rows(sys.A, static_cast<Eigen::Index>(first));
  Eigen::VectorXd qv = solver.solve(sys.b);
  res.report = solver.report();
  if (!num.identity()) {  // back to unknown order
    const Eigen::VectorXd qp = qv;
    for (std::size_t k = 0; k < num.position.size(); ++k)
      qv[static_cast<Eigen::Index>(k)] = qp[static_cast<Eigen::Index>(num.position[k])];
  }
  std::optional<ProjectionSystem> gathered;
  const auto whole = [&]() -> const ProjectionSystem& {
    if (res.assembly_ranks == 1) return sys;
    if (!gathered) gathered = whole_in_unknown_order(sys, num);
    return *gathered;
  };
  res.direct_check = compare_with_direct(d.ps, res.rows, std::function<const ProjectionSystem&()>(whole), qv,
                                         opt, res.report.solver);

  const std::size_t n = d.ps.size();
  if (mirror)
    res.q = expand_mirrored(*mirror, n, std::span<const double>(qv.data(), static_cast<std::size_t>(qv.size())));
  else
    res.q.assign(qv.data(), qv.data() + n);
  remove_fluid_mean(d.ps, std::span<double>(res.q));
  res.grad_q = gradient(scheme.correction_gradient, d, std::span<const double>(res.q));
  res.v.resize(n);
  for (std::size_t i = 0; i < n; ++i) res.v[i] = w[i] - res.grad_q[i];
  res.div_before = divergence(scheme.rhs_divergence, d, w);
  res.div_after = divergence(scheme.rhs_divergence, d, std::span<const Vec<D>>(res.v));
  if (opt.keep_system) res.system = res.assembly_ranks > 1 ? ProjectionSystem(whole()) : std::move(sys);
  return res;
}

#define SPHV_INSTANTIATE(D)                                                                   \
  template SparseMatrixR assemble_projection_matrix<D>(const ProjectionScheme&,               \
                                                       const Discretization<D>&,              \
                                                       const RowSelection&);                  \
  template SparseMatrixR assemble_projection_matrix<D>(LaplacianFormula,                      \
                                                       const Discretization<D>&);             \
  template Eigen::VectorXd assemble_projection_rhs<D>(const ProjectionScheme&,                \
                                                      const Discretization<D>&,               \
                                                      std::span<const Vec<D>>,                \
                                                      const RowSelection&);                   \
  template Eigen::VectorXd assemble_projection_rhs<D>(LaplacianFormula, const Discretization<D>&, \
                                                      std::span<const Vec<D>>);               \
  template ProjectionSystem assemble_projection<D>(const ProjectionScheme&,                   \
                                                   const Discretization<D>&,                  \
                                                   std::span<const Vec<D>>, const RowSelection&); \
  template ProjectionSystem assemble_projection<D>(LaplacianFormula, const Discretization<D>&, \
                                                   std::span<const Vec<D>>);                  \
  template void remove_fluid_mean<D>(const ParticleSet<D>&, std::span<double>);              \
  template ProjectionResult<D> project<D>(const Discretization<D>&, std::span<const Vec<D>>,  \
                                          const ProjectionOptions&);                          \
  template ProjectionResult<D> project<D>(const Discretization<D>&, std::span<const Vec<D>>,  \
                                          const ProjectionOptions&, Solver&);
SPHV_INSTANTIATE(2)
SPHV_INSTANTIATE(3)
#undef SPHV_INSTANTIATE

}  // namespace sphv
