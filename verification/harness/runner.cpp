#include "harness/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "harness/convergence.hpp"

namespace sphv::harness {

namespace {

// Cases that share every level's particles: same dim, kernel, layout, band,
// path and levels. The levels (cells) are part of the key: two sweeps may
// use one path label with different level lists (the projection and flow
// sweeps do), and each case must run on its own levels.
std::string geometry_key(const CaseSpec& c) {
  return fmt::format("{}|{}|{}|{}|{}|{}|{}|{}", c.dim, kernel_name(c.kernel), c.layout.name,
                     c.layout.jitter, c.layout.seed, c.layout.band, c.path.label(),
                     fmt::join(c.path.cells, ","));
}

// Rough cost of one level (particle pairs, weighted by the kind's cost per
// pair): the progress bar and partition_cases.
double level_cost(const CaseSpec& c, const Level& l, std::size_t n_cases) {
  const double ratio = l.h / l.dx;
  const CaseKind& kind = find_case_kind(c.kind);
  const double per_pair = kind.cost_per_pair ? kind.cost_per_pair(c) : 1.0;
  return std::pow(static_cast<double>(l.cells) + 2.0 * ratio, c.dim) * std::pow(ratio, c.dim) *
         static_cast<double>(n_cases) * per_pair;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// `done`: the estimated cost done before this group, on the progress bar's
// scale; each level adds its own.
template <int D>
void run_group(const std::vector<const CaseSpec*>& group, std::vector<std::vector<ResultRow>>& out,
               const std::vector<std::size_t>& slot, double done, double total,
               const RunOptions& opt, StudyRun& timing) {
  const CaseSpec& first = *group.front();
  const auto& kind_of = [](const CaseSpec& c) -> const CaseKind& { return find_case_kind(c.kind); };
  for (int k = 0; k < static_cast<int>(first.path.cells.size()); ++k) {
    const Level level = level_of(first.path, k);
    const auto t_geometry = std::chrono::steady_clock::now();
    const auto geometry = std::make_unique<LevelGeometry<D>>(first.layout, level, first.kernel);
    timing.geometry_seconds += seconds_since(t_geometry);
    for (std::size_t g = 0; g < group.size(); ++g) {
      const auto t_case = std::chrono::steady_clock::now();
      CaseSpec c = *group[g];
      if (!opt.mutation.empty()) c.params["mutation"] = opt.mutation;
      const CaseKind& kind = kind_of(c);
      const auto& run = [&]() {
        if constexpr (D == 2) return kind.run2; else return kind.run3;
      }();
      if (!run) throw std::invalid_argument(fmt::format("case kind '{}' has no {}D cases", c.kind, D));
      auto rows = run(c, *geometry);
      auto& dst = out[slot[g]];
      dst.insert(dst.end(), std::make_move_iterator(rows.begin()), std::make_move_iterator(rows.end()));
      timing.case_seconds[slot[g]] += seconds_since(t_case);
    }
    done += level_cost(first, level, group.size());
    if (opt.progress)
      opt.progress(done / total, fmt::format("{} level {}", geometry_key(first), k));
  }
}

}  // namespace

void fill_observed_orders(std::vector<ResultRow>& rows) {
  std::map<std::tuple<std::string, std::string, std::string>, const ResultRow*> previous;
  for (auto& r : rows) {
    const auto key = std::make_tuple(r.case_name, r.region, r.norm);
    auto it = previous.find(key);
    r.observed_order.reset();
    if (it != previous.end() && it->second->level == r.level - 1)
      r.observed_order = pairwise_order(it->second->dx, it->second->error, r.dx, r.error);
    previous[key] = &r;
  }
}

namespace {

/// Cases grouped by geometry, groups in the study order of their first case.
struct GeometryGroups {
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::size_t>> cases;
};

GeometryGroups group_cases(const Study& study, const std::vector<std::size_t>& only) {
  GeometryGroups g;
  auto add = [&](std::size_t i) {
    const std::string key = geometry_key(study.cases[i]);
    if (!g.cases.count(key)) g.order.push_back(key);
    g.cases[key].push_back(i);
  };
  if (only.empty()) {
    for (std::size_t i = 0; i < study.cases.size(); ++i) add(i);
  } else {
    for (std::size_t i : only) add(i);
  }
  return g;
}

double group_cost(const Study& study, const std::vector<std::size_t>& cases) {
  const CaseSpec& c = study.cases[cases.front()];
  double total = 0.0;
  for (int k = 0; k < static_cast<int>(c.path.cells.size()); ++k)
    total += level_cost(c, level_of(c.path, k), cases.size());
  return total;
}

// (estimated cost, position in g.order), largest first; ties in study order.
std::vector<std::pair<double, std::size_t>> groups_by_cost(const Study& study, const GeometryGroups& g) {
  std::vector<std::pair<double, std::size_t>> by_cost;
  for (std::size_t k = 0; k < g.order.size(); ++k)
    by_cost.emplace_back(group_cost(study, g.cases.at(g.order[k])), k);
  std::stable_sort(by_cost.begin(), by_cost.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  return by_cost;
}

}  // namespace

std::vector<std::vector<std::size_t>> partition_cases(const Study& study, int parts) {
  if (parts < 1) throw std::invalid_argument("partition_cases: parts must be >= 1");
  const GeometryGroups g = group_cases(study, {});
  const auto by_cost = groups_by_cost(study, g);
  std::vector<double> load(static_cast<std::size_t>(parts), 0.0);
  std::vector<std::vector<std::size_t>> out(static_cast<std::size_t>(parts));
  for (const auto& [cost, k] : by_cost) {
    const auto p = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    load[p] += cost;
    const auto& cases = g.cases.at(g.order[k]);
    out[p].insert(out[p].end(), cases.begin(), cases.end());
  }
  for (auto& part : out) std::sort(part.begin(), part.end());
  return out;
}

StudyRun run_study(const Study& study, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i : opt.only)
    if (i >= study.cases.size()) throw std::invalid_argument("run_study: case index out of range");
  // Group cases by geometry, keeping the study order of groups and of cases.
  const bool dynamic = static_cast<bool>(opt.next_group);
  const GeometryGroups grouped = group_cases(study, dynamic ? std::vector<std::size_t>{} : opt.only);
  const auto& groups = grouped.cases;
  std::vector<std::vector<ResultRow>> per_case(study.cases.size());
  StudyRun out;
  out.case_seconds.assign(study.cases.size(), 0.0);
  const auto run = [&](const std::string& key, double done, double total) {
    std::vector<const CaseSpec*> group;
    for (std::size_t i : groups.at(key)) group.push_back(&study.cases[i]);
    if (group.front()->dim == 2)
      run_group<2>(group, per_case, groups.at(key), done, total, opt, out);
    else
      run_group<3>(group, per_case, groups.at(key), done, total, opt, out);
  };
  if (dynamic) {
    // Progress is what every rank has taken so far: the groups before this
    // ticket, plus this group's levels.
    const auto by_cost = groups_by_cost(study, grouped);
    double total = 0.0;
    for (const auto& [cost, k] : by_cost) total += cost;
    std::vector<double> before(by_cost.size(), 0.0);
    for (std::size_t t = 1; t < by_cost.size(); ++t) before[t] = before[t - 1] + by_cost[t - 1].first;
    for (long t = opt.next_group(); t >= 0 && static_cast<std::size_t>(t) < by_cost.size(); t = opt.next_group())
      run(grouped.order[by_cost[static_cast<std::size_t>(t)].second], before[static_cast<std::size_t>(t)], total);
  } else {
    double total = 0.0, done = 0.0;
    for (const auto& key : grouped.order) total += group_cost(study, groups.at(key));
    for (const auto& key : grouped.order) {
      run(key, done, total);
      done += group_cost(study, groups.at(key));
    }
  }
  for (std::size_t i = 0; i < per_case.size(); ++i) {
    out.row_case.insert(out.row_case.end(), per_case[i].size(), i);
    out.rows.insert(out.rows.end(), std::make_move_iterator(per_case[i].begin()),
                    std::make_move_iterator(per_case[i].end()));
  }
  fill_observed_orders(out.rows);
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace sphv::harness
