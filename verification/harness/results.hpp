#pragma once
// The results table of interfaces.md "Study results": DIR/results.csv and
// DIR/results.json with the same rows, both written atomically; the JSON also
// records the study document, the build (build_info_json()), a convergence
// summary per case and the outcome of the checks. And the console tables.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/case.hpp"
#include "harness/convergence.hpp"
#include "harness/study.hpp"

namespace sphv::harness {

/// The CSV columns, in order: the 18 of interfaces.md, then dim, band, field_expr.
const std::vector<std::string>& result_columns();

/// One error sequence: a case's rows of one region and norm, by level.
struct Sequence {
  std::string case_name, region, norm;
  std::vector<const ResultRow*> rows;  ///< ordered by level
  std::vector<double> dx() const;
  std::vector<double> h() const;
  std::vector<double> error() const;
};
/// The sequences of a table, in table order.
std::vector<Sequence> sequences(const std::vector<ResultRow>& rows);

/// Least-squares order, asymptotic-range flag and Richardson/GCI estimate of
/// the finest three levels (errors treated as a scalar output), as JSON.
nlohmann::json convergence_summary(const Sequence& s);

void write_results_csv(const std::filesystem::path& file, const std::vector<ResultRow>& rows);
/// `extra` is merged into the top-level object (e.g. "checks", "run").
void write_results_json(const std::filesystem::path& file, const Study& study,
                        const std::vector<ResultRow>& rows, const nlohmann::json& extra);

/// A deal.II-style convergence table per case: one line per level with the
/// error and rate columns of every region and norm.
void print_convergence_tables(std::ostream& out, const std::vector<ResultRow>& rows);

}  // namespace sphv::harness
