#pragma once
// Expected behaviour from theory (issue 3). Each check states what the
// mathematics or the literature predicts for a family of cases, with its
// source, and is evaluated on the results table of whatever study ran: it
// applies to every case of the table that matches it. PASS/FAIL comes from
// these statements, never from baselines (baselines.hpp guards regressions).
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/case.hpp"

namespace sphv::harness {

struct CheckOutcome {
  std::string check;      ///< the check's id, e.g. "dgaf-exact-on-constants"
  std::string case_name;  ///< the case (or "A vs B" for comparisons)
  int level = -1;         ///< the failing / tested level; -1 for the whole sequence
  bool passed = false;
  std::string expected, observed;
  std::string source;     ///< where the expectation comes from
};

/// What each check states, for `sphv list checks` and the README.
struct CheckInfo {
  std::string id, statement, source;
};
const std::vector<CheckInfo>& theory_checks();

std::vector<CheckOutcome> run_theory_checks(const std::vector<ResultRow>& rows);

nlohmann::json checks_json(const std::vector<CheckOutcome>& outcomes);
/// Per check: cases tested, passed, failed; then every failure (or every
/// outcome) as "FAIL check case level: expected ..., observed ...".
void print_check_summary(std::ostream& out, const std::vector<CheckOutcome>& outcomes,
                         bool failures_only);

}  // namespace sphv::harness
