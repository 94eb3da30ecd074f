#pragma once
// The case interface of the verification harness.
//
// A study (study.hpp) expands into cases. A *case* is everything that names
// one convergence sequence -- case kind, operator, formula, kernel, field,
// layout, refinement path -- and a *level* is one (dx, h) point on that path.
// For every level the runner builds the particle geometry once
// (LevelGeometry: layout, neighbour list, densities, regions) and hands it to
// every case that shares it; a case kind turns (case, geometry) into rows of
// the results table (docs/formats.md §4).
//
// A case kind is a small registered plug-in. Adding one is one new file in
// verification/harness/ (globbed by CMake) containing
//
//   namespace { const sphv::harness::CaseRegistration reg{{
//       .name = "projection", .description = "...",
//       .validate = ..., .run2 = ..., .run3 = ...}}; }
//
// operator_cases.cpp (gradient, Laplacian, divergence) is the model;
// projection_cases.cpp and the flow cases follow the same pattern, so every
// kind lands in the one results table.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/field_properties.hpp"
#include "harness/field_samples.hpp"
#include "sphv/formulas.hpp"
#include "sphv/kernel.hpp"
#include "sphv/layout.hpp"
#include "sphv/neighbors.hpp"
#include "sphv/operators.hpp"
#include "sphv/particle_system.hpp"
#include "sphv/particles.hpp"

namespace sphv::harness {

/// How particles are placed (docs/formats.md §5: "layout", "jitter").
struct LayoutSpec {
  std::string name = "lattice";  ///< lattice | jittered | hexagonal
  LatticeKind lattice = LatticeKind::Square;
  double jitter = 0.0;           ///< fraction of dx (jittered only)
  std::uint64_t seed = 1;        ///< jitter seed (fixed: results are deterministic)
  bool band = true;              ///< boundary band of width h (method.md §4)
};

/// How h and dx shrink together (Quinlan, Basa & Lastiwka 2006; method.md §6).
/// The domain is the unit box [0,1]^D; level k has dx = 1 / cells[k].
struct PathSpec {
  std::string name = "fixed-ratio";  ///< fixed-ratio | fixed-h | h-sqrt-dx
  double ratio = 2.0;                ///< fixed-ratio: h = ratio * dx
  double h = 0.2;                    ///< fixed-h: h
  double c = 0.5;                    ///< h-sqrt-dx: h = c * sqrt(dx)
  std::vector<int> cells;            ///< particles per unit length, one per level
  /// "fixed-ratio-3", "fixed-h-0.2", "h-sqrt-dx-0.5": the path with its parameter.
  std::string label() const;
};

/// One refinement level of a path.
struct Level {
  int index = 0;  ///< 0 = coarsest
  int cells = 0;  ///< particles per unit length
  double dx = 0.0, h = 0.0;
};
/// Level `index` of `path` (throws std::out_of_range for a bad index).
Level level_of(const PathSpec& path, int index);

/// One case: a convergence sequence, i.e. one row group of the results
/// table per level.
struct CaseSpec {
  std::string study;             ///< the study's name
  std::string kind = "operator"; ///< registered case kind (CaseKind::name)
  int dim = 2;
  std::string op;                ///< gradient | laplacian | divergence | projection | ...
  std::string formula;           ///< formula name (formulas.hpp names), kind-specific
  KernelType kernel = KernelType::Poly6;
  std::string field;             ///< the field's name in the table (e.g. "trig")
  std::string field_expr;        ///< its expression; vector fields "E1;E2[;E3]"
  /// What the checks know about the field (field_properties.hpp); null when
  /// the kind does not evaluate field_expr (its rows then carry none).
  FieldPropertiesPtr field_properties;
  LayoutSpec layout;
  PathSpec path;
  nlohmann::json params = nlohmann::json::object();  ///< kind-specific extras

  /// The `case` column: "op/formula/kernel/field/layout/band|no-band/path/Nd",
  /// unique within a study.
  std::string name() const;
};

/// The layout of one level with everything operators read. Built once per
/// (dim, kernel, layout, dx, h) and shared by every case at that level; it
/// does not move (the references below point into `system`).
template <int D>
struct LevelGeometry {
  LevelGeometry(const LayoutSpec& layout, const Level& level, KernelType kernel);
  LevelGeometry(const LevelGeometry&) = delete;
  LevelGeometry& operator=(const LevelGeometry&) = delete;

  Level level;
  Box<D> box;            ///< the fluid domain [0,1]^D
  LayoutOptions options; ///< what make_layout was given
  /// The layout (fluid particles first, then the band), its neighbours at
  /// radius h and its densities (summed; the band's rho0, docs/method.md §4).
  ParticleSystem<D> system;
  // The parts of `system`, by the names the case kinds use.
  const Kernel<D>& kernel;
  const ParticleSet<D>& ps;
  const NeighborList& nl;
  const Discretization<D>& disc;
  /// 1 for fluid particles whose full support lies inside the fluid box
  /// (region "interior", in_interior with radius h).
  std::vector<std::uint8_t> interior;
  /// The formulas' per-particle set-ups at this level (operators.hpp), kept
  /// for the next field: the runner runs a level's cases one after another,
  /// so no two threads share it. Bit-identical to evaluating without it.
  mutable SetupCache<D> setups;
  /// The manufactured fields at this level's particles, with their exact
  /// derivatives (field_samples.hpp), kept for the next case; as `setups`,
  /// one thread at a time.
  mutable FieldSamples<D> fields{ps};

  std::size_t n_fluid() const { return ps.count(Kind::Fluid); }
};

/// One row of the results table (docs/formats.md §4), plus three
/// extension columns: dim, band, field_expr.
struct ResultRow {
  std::string study, case_name, op, formula, kernel, field, layout;
  double jitter = 0.0;
  std::string path;
  int level = 0;
  std::size_t n_particles = 0;  ///< fluid particles
  double dx = 0.0, h = 0.0, h_over_dx = 0.0;
  std::string region;           ///< interior | all (fluid particles)
  std::string norm;             ///< l2 (root mean square) | linf
  double error = 0.0;           ///< absolute; NaN when the formula gives no value
  std::optional<double> observed_order;  ///< pairwise vs the previous level (runner fills it)
  int dim = 2;
  bool band = true;
  std::string field_expr;
  FieldPropertiesPtr field_properties;  ///< the case's (not a CSV column)
};

/// The four rows (interior|all x l2|linf) of one case at one level from the
/// absolute error at every particle (only fluid entries are read; size
/// ps.size()). Any NaN in a region makes that region's errors NaN.
template <int D>
std::vector<ResultRow> error_rows(const CaseSpec& c, const LevelGeometry<D>& g,
                                  std::span<const double> error_per_particle);

/// A case kind: a plug-in that evaluates cases of one family.
struct CaseKind {
  std::string name;         ///< the study's "kind" value
  std::string description;  ///< one line for `sphv list cases` / --help
  /// Throws std::invalid_argument naming the problem when the case cannot
  /// run (unknown operator, formula or field for this kind); called when a
  /// study is loaded, before anything runs.
  std::function<void(const CaseSpec&)> validate;
  /// Rows of `c` at one level, for a 2D and a 3D geometry.
  std::function<std::vector<ResultRow>(const CaseSpec& c, const LevelGeometry<2>& g)> run2;
  std::function<std::vector<ResultRow>(const CaseSpec& c, const LevelGeometry<3>& g)> run3;
  /// Every formula this kind offers for `op` (expands "formulas": "all").
  std::function<std::vector<std::string>(const std::string& op)> all_formulas;
  /// A case's cost per particle pair relative to an operator case's, for
  /// balancing ranks and shards (partition_cases) and the progress bar;
  /// empty means 1. A rough figure is enough: results do not depend on it.
  std::function<double(const CaseSpec& c)> cost_per_pair;
};

/// Registers a case kind at static-initialisation time (one per file).
struct CaseRegistration {
  explicit CaseRegistration(CaseKind kind);
};

/// The registered kinds, sorted by name.
std::vector<const CaseKind*> case_kinds();
/// The kind called `name`; throws std::invalid_argument listing the known kinds.
const CaseKind& find_case_kind(std::string_view name);

}  // namespace sphv::harness
