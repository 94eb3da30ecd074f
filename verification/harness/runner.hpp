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
};

struct StudyRun {
  std::vector<ResultRow> rows;
  double seconds = 0.0;
};

StudyRun run_study(const Study& study, const RunOptions& options = {});

/// The refinement variable of observed orders: dx on every path (on
/// fixed-ratio paths dx and h are proportional, so the order is the same in
/// h; on h-sqrt-dx a rate dx^p is h^(2p)).
inline constexpr const char* kOrderVariable = "dx";

/// Fills observed_order of every row: the pairwise order against the same
/// (case, region, norm) at the previous level, from the actual dx.
void fill_observed_orders(std::vector<ResultRow>& rows);

}  // namespace sphv::harness
