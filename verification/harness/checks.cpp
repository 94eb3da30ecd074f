#include "harness/checks.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <ostream>

#include <fmt/format.h>

#include "harness/check_rules.hpp"

namespace sphv::harness {

CaseTable::CaseTable(const std::vector<ResultRow>& rows) {
  for (const auto& r : rows) {
    auto [it, fresh] = index_.try_emplace(r.case_name, views_.size());
    if (fresh) views_.push_back(CaseView{&r, {}});
    auto& v = views_[it->second];
    v.series[r.region + "/" + r.norm].push_back(&r);
  }
}

const CaseView* CaseTable::find(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : &views_[it->second];
}

std::vector<double> CaseView::errors(const std::string& region, const std::string& norm) const {
  std::vector<double> e;
  auto it = series.find(region + "/" + norm);
  if (it != series.end())
    for (auto* r : it->second) e.push_back(r->error);
  return e;
}
std::vector<double> CaseView::dx(const std::string& region, const std::string& norm) const {
  std::vector<double> e;
  auto it = series.find(region + "/" + norm);
  if (it != series.end())
    for (auto* r : it->second) e.push_back(r->dx);
  return e;
}

std::string case_with_field(const ResultRow& meta, const std::string& formula,
                            const std::string& field) {
  // The case name is op/formula/kernel/field/rest (CaseSpec::name()).
  std::string n = meta.case_name;
  const auto p1 = n.find('/'), p2 = n.find('/', p1 + 1), p3 = n.find('/', p2 + 1),
             p4 = n.find('/', p3 + 1);
  return n.substr(0, p1 + 1) + formula + n.substr(p2, p3 - p2 + 1) + field + n.substr(p4);
}

const std::vector<CheckInfo>& theory_checks() {
  static const std::vector<CheckInfo> info = [] {
    std::vector<CheckInfo> v;
    for (const auto& r : check_rules()) v.push_back(r.info);
    return v;
  }();
  return info;
}

std::vector<CheckOutcome> run_theory_checks(const std::vector<ResultRow>& rows) {
  const CaseTable table(rows);
  std::vector<CheckOutcome> out;
  for (const auto& rule : check_rules())
    for (const auto& view : table.views())
      if (rule.applies(*view.meta)) {
        auto got = rule.evaluate(view, table);
        for (auto& o : got) {
          o.check = rule.info.id;
          o.source = rule.info.source;
          if (o.case_name.empty()) o.case_name = view.meta->case_name;
          out.push_back(std::move(o));
        }
      }
  return out;
}

nlohmann::json checks_json(const std::vector<CheckOutcome>& outcomes) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& o : outcomes)
    j.push_back({{"check", o.check}, {"case", o.case_name}, {"level", o.level},
                 {"passed", o.passed}, {"expected", o.expected}, {"observed", o.observed},
                 {"source", o.source}});
  return j;
}

void print_check_summary(std::ostream& out, const std::vector<CheckOutcome>& outcomes,
                         bool failures_only) {
  std::map<std::string, std::pair<int, int>> tally;  // passed, failed
  for (const auto& o : outcomes) (o.passed ? tally[o.check].first : tally[o.check].second)++;
  out << "\nTheory checks (expected behaviour from the literature; sphv list checks):\n";
  for (const auto& info : theory_checks()) {
    const auto it = tally.find(info.id);
    if (it == tally.end()) {
      out << fmt::format("  {:<34} no matching cases in this study\n", info.id);
      continue;
    }
    out << fmt::format("  {:<34} {:>5} passed {:>5} failed   [{}]\n", info.id, it->second.first,
                       it->second.second, info.source);
  }
  for (const auto& o : outcomes)
    if (!o.passed || !failures_only)
      out << fmt::format("{} {} {}{}: expected {}; observed {}\n", o.passed ? "PASS" : "FAIL",
                         o.check, o.case_name, o.level >= 0 ? fmt::format(" level {}", o.level) : "",
                         o.expected, o.observed);
}

}  // namespace sphv::harness
