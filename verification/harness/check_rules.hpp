#pragma once
// The rule set behind checks.hpp: each rule selects cases by their table
// columns and evaluates its expectation on a case's error sequences
// (check_rules.cpp holds the rules, one per theoretical statement).
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "harness/checks.hpp"

namespace sphv::harness {

/// A case's rows grouped by "region/norm", ordered by level.
struct CaseView {
  const ResultRow* meta = nullptr;  ///< the case's first row (its columns)
  std::map<std::string, std::vector<const ResultRow*>> series;
  std::vector<double> errors(const std::string& region, const std::string& norm) const;
  std::vector<double> dx(const std::string& region, const std::string& norm) const;
};

class CaseTable {
 public:
  explicit CaseTable(const std::vector<ResultRow>& rows);
  const std::vector<CaseView>& views() const { return views_; }
  const CaseView* find(const std::string& case_name) const;

 private:
  std::vector<CaseView> views_;
  std::map<std::string, std::size_t> index_;
};

/// The name of the case like `meta` but with another formula and field.
std::string case_with_field(const ResultRow& meta, const std::string& formula,
                            const std::string& field);

struct CheckRule {
  CheckInfo info;
  std::function<bool(const ResultRow& meta)> applies;
  std::function<std::vector<CheckOutcome>(const CaseView&, const CaseTable&)> evaluate;
};
const std::vector<CheckRule>& check_rules();

}  // namespace sphv::harness
