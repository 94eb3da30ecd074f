#pragma once
// Runs a study: builds each level's geometry once, evaluates every case that
// shares it through its case kind (case.hpp), then fills the pairwise
// observed orders. Rows come out in study order (case, level, region, norm),
// each computed by deterministic code, so the table does not depend on the
// thread count.
#include <functional>
#include <string>
#include <vector>

#include "harness/case.hpp"
#include "harness/study.hpp"

namespace sphv::harness {

struct RunOptions {
  /// Called after each (sequence, level) with the fraction of work done and a label.
  std::function<void(double fraction, const std::string& label)> progress;
  /// Developer option: a mutation name put into every case's params (mutants.hpp).
  std::string mutation;
  /// Run only these cases (indices into Study::cases); empty: every case.
  /// A shard's part (partition_cases); MPI ranks use next_group instead.
  std::vector<std::size_t> only;
  /// Dynamic balancing (MPI ranks sharing a SharedCounter): when set, the
  /// groups of cases that share their levels' geometry are taken largest
  /// estimated cost first, and this run does group t of that order for each
  /// ticket t this returns, until a ticket is past the last group. Every
  /// rank calling it on one shared counter runs each group exactly once;
  /// which rank runs which does not change a row. Ignores `only`.
  std::function<long()> next_group;
};

struct StudyRun {
  std::vector<ResultRow> rows;
  /// Each row's case (index into Study::cases): a case kind may name its
  /// rows otherwise (projection rows carry CASE:QUANTITY as their field).
  std::vector<std::size_t> row_case;
  /// Wall seconds of each case over its levels (index into Study::cases; 0
  /// for a case this run did not run), and of building the levels' shared
  /// geometry (neighbours, densities), which no single case owns.
  std::vector<double> case_seconds;
  double geometry_seconds = 0.0;
  double seconds = 0.0;
  /// A merged run's parts (shards or ranks, in part order): each one's wall
  /// seconds, and rank 0's seconds gathering and merging them (0 for
  /// --merge, which reads files). Empty/0 for one process; not written to
  /// results.json (time, not results), shown by --profile.
  std::vector<double> part_seconds;
  double merge_seconds = 0.0;
};

StudyRun run_study(const Study& study, const RunOptions& options = {});

/// The study's cases split into `parts` parts (`sphv verify --shard K/N`, MPI
/// ranks): cases that share their levels' geometry stay together, and the
/// groups are dealt largest first to the part with the least estimated cost
/// so far (particle pairs over every level; ties to the lower part).
/// Deterministic; each part's indices in study order; a part may be empty.
std::vector<std::vector<std::size_t>> partition_cases(const Study& study, int parts);

/// The refinement variable of observed orders: dx on every path (on
/// fixed-ratio paths dx and h are proportional, so the order is the same in
/// h; on h-sqrt-dx a rate dx^p is h^(2p)).
inline constexpr const char* kOrderVariable = "dx";

/// Fills observed_order of every row: the pairwise order against the same
/// (case, region, norm) at the previous level, from the actual dx.
void fill_observed_orders(std::vector<ResultRow>& rows);

}  // namespace sphv::harness
