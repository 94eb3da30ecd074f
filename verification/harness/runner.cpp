#include "harness/runner.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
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

// Rough cost of one level (particle pairs), for the progress bar only.
double level_cost(const CaseSpec& c, const Level& l, std::size_t n_cases) {
  const double ratio = l.h / l.dx;
  return std::pow(static_cast<double>(l.cells) + 2.0 * ratio, c.dim) * std::pow(ratio, c.dim) *
         static_cast<double>(n_cases);
}

template <int D>
void run_group(const std::vector<const CaseSpec*>& group, std::vector<std::vector<ResultRow>>& out,
               const std::vector<std::size_t>& slot, double& done, double total,
               const RunOptions& opt) {
  const CaseSpec& first = *group.front();
  const auto& kind_of = [](const CaseSpec& c) -> const CaseKind& { return find_case_kind(c.kind); };
  for (int k = 0; k < static_cast<int>(first.path.cells.size()); ++k) {
    const Level level = level_of(first.path, k);
    const auto geometry = std::make_unique<LevelGeometry<D>>(first.layout, level, first.kernel);
    for (std::size_t g = 0; g < group.size(); ++g) {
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

StudyRun run_study(const Study& study, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  // Group cases by geometry, keeping the study order of groups and of cases.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const std::string key = geometry_key(study.cases[i]);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(i);
  }
  double total = 0.0, done = 0.0;
  for (const auto& key : order) {
    const CaseSpec& c = study.cases[groups[key].front()];
    for (int k = 0; k < static_cast<int>(c.path.cells.size()); ++k)
      total += level_cost(c, level_of(c.path, k), groups[key].size());
  }
  std::vector<std::vector<ResultRow>> per_case(study.cases.size());
  for (const auto& key : order) {
    std::vector<const CaseSpec*> group;
    for (std::size_t i : groups[key]) group.push_back(&study.cases[i]);
    if (group.front()->dim == 2)
      run_group<2>(group, per_case, groups[key], done, total, opt);
    else
      run_group<3>(group, per_case, groups[key], done, total, opt);
  }
  StudyRun out;
  for (auto& rows : per_case)
    out.rows.insert(out.rows.end(), std::make_move_iterator(rows.begin()),
                    std::make_move_iterator(rows.end()));
  fill_observed_orders(out.rows);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sphv::harness
