#include "harness/baselines.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

#include <fmt/format.h>

#include "sphv/atomic_file.hpp"

namespace sphv::harness {

namespace {

constexpr const char* kColumns[4] = {"interior_l2", "interior_linf", "all_l2", "all_linf"};
using Key = std::pair<std::string, int>;  // case, level
using Values = std::array<double, 4>;

int column_of(const ResultRow& r) {
  return (r.region == "interior" ? 0 : 2) + (r.norm == "l2" ? 0 : 1);
}

std::map<Key, Values> tabulate(const std::vector<ResultRow>& rows) {
  std::map<Key, Values> t;
  for (const auto& r : rows) {
    auto [it, fresh] = t.try_emplace({r.case_name, r.level});
    if (fresh) it->second.fill(std::nan(""));
    it->second[static_cast<std::size_t>(column_of(r))] = r.error;
  }
  return t;
}

std::string text(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "nan"; }

std::map<Key, Values> read(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::map<Key, Values> t;
  std::string line;
  std::getline(in, line);  // header
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != 6)
      throw std::runtime_error(fmt::format("{}:{}: expected 6 columns", file.string(), lineno));
    Values v;
    for (int k = 0; k < 4; ++k) v[static_cast<std::size_t>(k)] = cells[2 + k] == "nan" ? std::nan("") : std::stod(cells[2 + k]);
    t[{cells[0], std::stoi(cells[1])}] = v;
  }
  return t;
}

bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= kBaselineRelTol * std::abs(b) + kBaselineAbsTol;
}

std::vector<std::string> differences(const std::map<Key, Values>& base,
                                     const std::map<Key, Values>& now) {
  std::vector<std::string> out;
  for (const auto& [key, v] : now) {
    auto it = base.find(key);
    if (it == base.end()) {
      out.push_back(fmt::format("{} level {}: new (not in the baseline)", key.first, key.second));
      continue;
    }
    for (std::size_t k = 0; k < 4; ++k)
      if (!same(v[k], it->second[k]))
        out.push_back(fmt::format("{} level {} {}: baseline {} now {}", key.first, key.second,
                                  kColumns[k], text(it->second[k]), text(v[k])));
  }
  for (const auto& [key, v] : base)
    if (!now.count(key))
      out.push_back(fmt::format("{} level {}: removed (in the baseline, not in the results)",
                                key.first, key.second));
  return out;
}

}  // namespace

std::filesystem::path baseline_path(const std::filesystem::path& dir, const std::string& study) {
  return dir / (study + ".csv");
}

std::vector<std::string> compare_to_baseline(const std::filesystem::path& file,
                                             const std::vector<ResultRow>& rows) {
  if (!std::filesystem::exists(file))
    return {fmt::format("no baseline {} (create it with sphv verify --update-baselines)",
                        file.string())};
  return differences(read(file), tabulate(rows));
}

std::vector<std::string> update_baseline(const std::filesystem::path& file,
                                         const std::vector<ResultRow>& rows) {
  const auto now = tabulate(rows);
  const auto moved = std::filesystem::exists(file) ? differences(read(file), now)
                                                   : std::vector<std::string>{"(new file)"};
  std::ostringstream out;
  out << "case,level,interior_l2,interior_linf,all_l2,all_linf\n";
  for (const auto& [key, v] : now)
    out << key.first << "," << key.second << "," << text(v[0]) << "," << text(v[1]) << ","
        << text(v[2]) << "," << text(v[3]) << "\n";
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  write_file_atomically(file, out.str());
  return moved;
}

void print_baseline_changes(std::ostream& out, const std::filesystem::path& file,
                            const std::vector<std::string>& moved) {
  out << fmt::format("baseline {}: {} change(s)\n", file.string(), moved.size());
  for (const auto& m : moved) out << "  moved: " << m << "\n";
}

}  // namespace sphv::harness
