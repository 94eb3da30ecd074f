// `sphv verify`: run a verification study and write its results table
// (docs/formats.md "Study results").
//
//   sphv verify                              # the default study -> results/
//   sphv verify --study quick --check        # what ctest runs (label verification;quick)
//   sphv verify --study my.json --out runs/a # a user's study file (README "Study files")
//   sphv verify --study quick --update-baselines
//   sphv verify --print-study default        # the built-in study as JSON
//   sphv verify --study full --shard 2/4 --out parts/2    # one part of a job array
//   sphv verify --study full --merge parts/1 parts/2 parts/3 parts/4 --check
//   mpirun -n 2 sphv verify --study full --check          # the cases over 2 ranks
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/command.hpp"
#include "cli/external_run.hpp"
#include "cli/list_topics.hpp"
#include "cli/verify_parts.hpp"
#include "harness/baselines.hpp"
#include "harness/checks.hpp"
#include "harness/fields.hpp"
#include "harness/guide.hpp"
#include "harness/mutants.hpp"
#include "harness/results.hpp"
#include "harness/runner.hpp"
#include "harness/study.hpp"
#include "harness/thesis_claims.hpp"
#include "sphv/parallel.hpp"

namespace sphv::cli {
namespace {

using namespace sphv::harness;

struct VerifyOptions {
  std::string study = "default";
  std::string out = "results";
  std::string baselines = std::string(SPHV_SOURCE_DIR) + "/verification/baselines";
  std::string print_study;
  std::string mutate;
  std::string shard;               ///< --shard K/N (verify_parts.hpp)
  std::vector<std::string> merge;  ///< --merge DIR...
  bool profile = false;            ///< --profile: where the time went
  bool check = false, update_baselines = false, quiet = false, no_tables = false,
       all_checks = false;
  // --external: another code's operators (cli/external_run.hpp, docs/formats.md §10.5).
  ExternalRunOptions external;
};

// A one-line progress bar on stderr, only when stderr is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(fileno(stderr))) {}
  void operator()(double fraction, const std::string&) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (fraction < 1.0 && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const int width = 40, filled = static_cast<int>(fraction * width + 0.5);
    const double s = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r[%s%s] %3.0f%%  %5.0f s", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), 100.0 * fraction, s);
    if (fraction >= 1.0) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

/// `--external`: the study's cases run through another program, then scored.
void run_external(const Study& study, const VerifyOptions& o) {
  ExternalRunOptions x = o.external;
  x.score.out = o.out;
  x.score.check = o.check;
  x.score.update_baselines = o.update_baselines;
  x.score.quiet = o.quiet;
  x.score.no_tables = o.no_tables;
  verify_external(study, x);
}

/// `--check`: exit 4 naming the failures, or one summary line.
template <class Checks, class Rows>
void judge(const Checks& checks, const std::filesystem::path& base, const Rows& rows,
           const std::string& study_name) {
  std::size_t failed = 0;
  for (const auto& c : checks) failed += c.failed();
  const auto regress = compare_to_baseline(base, rows);
  for (const auto& r : regress) std::cout << "REGRESSION " << r << "\n";
  if (failed || !regress.empty())
    throw StatusError(kExitCheckFailed,
                      fmt::format("verify --check: {} theory check(s) failed, {} baseline "
                                  "regression(s) (study '{}')",
                                  failed, regress.size(), study_name));
  int passed = 0, not_applicable = 0, excluded = 0;
  for (const auto& t : tally_checks(checks)) {
    passed += t.passed;
    not_applicable += t.not_applicable;
    excluded += t.excluded;
  }
  std::cout << fmt::format("verify --check: all {} theory checks passed ({} cases passed, {} not "
                           "applicable, {} excluded); baseline {} matches\n",
                           theory_checks().size(), passed, not_applicable, excluded, base.string());
}

/// results.json's run.case_seconds: each case's wall time over its levels, in study order.
nlohmann::json case_seconds_json(const Study& study, const StudyRun& res) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < study.cases.size() && i < res.case_seconds.size(); ++i)
    out.push_back({{"case", study.cases[i].name()}, {"seconds", res.case_seconds[i]}});
  return out;
}

/// The wall seconds of a merged run's slowest part (a user's wait on ranks
/// run side by side), or of the whole run in one process.
double slowest_part_seconds(const StudyRun& res) {
  return res.part_seconds.empty() ? res.seconds : *std::max_element(res.part_seconds.begin(), res.part_seconds.end());
}

/// --profile: where the time went, slowest cases first, and by kind and operator.
void print_profile(std::ostream& out, const Study& study, const StudyRun& res) {
  constexpr std::size_t kShown = 15;
  std::vector<std::size_t> order(std::min(study.cases.size(), res.case_seconds.size()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return res.case_seconds[a] > res.case_seconds[b]; });
  double cases_total = 0.0;
  std::map<std::string, std::pair<double, int>> by_kind;
  for (std::size_t i : order) {
    const CaseSpec& c = study.cases[i];
    cases_total += res.case_seconds[i];
    auto& k = by_kind[c.kind + " " + c.op];
    k.first += res.case_seconds[i];
    ++k.second;
  }
  out << fmt::format("\nProfile (--profile): {:.1f} s in cases, {:.1f} s building the levels' geometry "
                     "(neighbours, densities; shared by the cases of a group), {:.1f} s in all\n",
                     cases_total, res.geometry_seconds, res.seconds);
  if (!res.part_seconds.empty())
    out << fmt::format("  parts (ranks or shards): {:.1f} s each, the slowest {:.1f} s over the mean; "
                       "gathering and merging them on rank 0: {:.1f} s\n",
                       fmt::join(res.part_seconds, " s, "),
                       slowest_part_seconds(res) - res.seconds / static_cast<double>(res.part_seconds.size()),
                       res.merge_seconds);
  out << fmt::format("  {:>9}  {:>6}  {}\n", "seconds", "share", "slowest cases");
  for (std::size_t r = 0; r < order.size() && r < kShown; ++r)
    out << fmt::format("  {:9.2f}  {:5.1f}%  {}\n", res.case_seconds[order[r]],
                       100.0 * res.case_seconds[order[r]] / std::max(res.seconds, 1e-12),
                       study.cases[order[r]].name());
  out << fmt::format("  {:>9}  {:>6}  {}\n", "seconds", "cases", "by kind and operator");
  for (const auto& [kind, t] : by_kind) out << fmt::format("  {:9.2f}  {:>6}  {}\n", t.first, t.second, kind);
}

/// The judging and writing of a finished run (one process, merged shards or
/// ranks alike): results.csv/json, tables, checks, baselines. `provenance`
/// goes into results.json's "run" (ranks, shards: how it was run, not what).
void report(const Study& study, const StudyRun& res, const VerifyOptions& o, nlohmann::json provenance) {
  const std::filesystem::path dir(o.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw StatusError(kExitError, fmt::format("cannot create --out {}: {}", o.out, ec.message()));
  // The harness is the only judge: checks, fits, the thesis's claims and the
  // usage guide all go into results.json, which the report only renders.
  const auto checks = run_theory_checks(res.rows);
  nlohmann::json fits = fits_json(res.rows);
  nlohmann::json claims = thesis_claims_json(res.rows);
  provenance["seconds"] = res.seconds;
  provenance["mutation"] = o.mutate;
  provenance["geometry_seconds"] = res.geometry_seconds;
  provenance["case_seconds"] = case_seconds_json(study, res);
  nlohmann::json extra = {{"run", std::move(provenance)},
                          {"checks", checks_json(checks)},
                          {"claims", std::move(claims["claims"])},
                          {"findings", std::move(claims["findings"])},
                          {"guide", usage_guide_json(fits)},
                          {"fits", std::move(fits)}};
  write_results_csv(dir / "results.csv", res.rows);
  write_results_json(dir / "results.json", study, res.rows, extra);
  if (!o.quiet && !o.no_tables) print_convergence_tables(std::cout, res.rows);
  if (!o.quiet || o.check) print_check_summary(std::cout, checks, o.all_checks ? false : true);
  if (o.profile) print_profile(std::cout, study, res);
  // A merged run's seconds are its parts' sum (docs/formats.md §4.2); the
  // slowest part is what a user waited for on ranks run side by side.
  const std::string took =
      res.part_seconds.size() > 1
          ? fmt::format("{:.1f} s summed over {} parts, the slowest {:.1f} s", res.seconds, res.part_seconds.size(),
                        slowest_part_seconds(res))
          : fmt::format("{:.1f} s", res.seconds);
  std::cerr << fmt::format("sphv verify: {} rows in {}; wrote {} and {}\n", res.rows.size(), took,
                           (dir / "results.csv").string(), (dir / "results.json").string());

  const std::filesystem::path base = baseline_path(o.baselines, study.name);
  if (o.update_baselines) {
    const auto moved = update_baseline(base, res.rows);
    print_baseline_changes(std::cout, base, moved);
  }
  if (o.check) judge(checks, base, res.rows, study.name);
}

/// --shard, --merge and MPI exclude each other and --external; a shard is
/// judged only once merged.
void refuse_bad_parts(const VerifyOptions& o) {
  const bool ranks = parallel_size() > 1;
  if (!o.shard.empty() + !o.merge.empty() + ranks > 1)
    throw UsageError("--shard, --merge and mpirun -n R (R > 1) exclude each other");
  if ((!o.shard.empty() || !o.merge.empty() || ranks) && !o.external.command.empty())
    throw UsageError("--external runs on one process (its calls in parallel with --jobs); "
                     "--shard, --merge and MPI ranks are for sphv's own formulas");
  if (!o.shard.empty() && (o.check || o.update_baselines))
    throw UsageError("--shard writes one part of the study: judge the whole with --merge ... --check "
                     "(or --update-baselines)");
}

void run(const VerifyOptions& o) {
  if (!o.print_study.empty()) {
    std::cout << builtin_study(o.print_study).dump(2) << "\n";
    return;
  }
  if (!o.mutate.empty() && !is_known_mutation(o.mutate))
    throw UsageError("unknown --mutate '" + o.mutate + "' (known: drop-grad-rho)");
  refuse_bad_parts(o);
  std::optional<ShardSpec> shard;
  if (!o.shard.empty()) {
    try {
      shard = parse_shard(o.shard);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  Study study;
  try {
    study = load_study(o.study);
  } catch (const StudyError& e) {
    throw StatusError(kExitError, e.what());
  }
  if (!o.external.command.empty()) {
    run_external(study, o);
    return;
  }
  if (!o.merge.empty()) {
    const StudyRun merged = merge_shard_dirs(study, o.merge);
    report(study, merged, o, {{"shards", o.merge.size()}});
    return;
  }
  const bool writer = parallel_rank() == 0;
  if (writer && !shard) {  // an unusable --out fails now, not after the run
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) throw StatusError(kExitError, fmt::format("cannot create --out {}: {}", o.out, ec.message()));
  }
  if (!o.quiet && writer)
    std::cerr << fmt::format("sphv verify: study '{}' ({} cases{}) -> {}\n", study.name, study.cases.size(),
                             parallel_size() > 1 ? fmt::format(", {} ranks", parallel_size()) : "", o.out);
  ProgressBar bar(!o.quiet && writer);
  RunOptions ro;
  ro.progress = [&bar](double f, const std::string& l) { bar(f, l); };
  ro.mutation = o.mutate;
  if (shard) {
    run_shard(study, *shard, ro, o.out, o.quiet);
    return;
  }
  if (parallel_size() > 1) {
    const auto merged = run_across_ranks(study, ro);
    if (merged) report(study, *merged, o, {{"ranks", parallel_size()}});
    return;
  }
  report(study, run_study(study, ro), o, nlohmann::json::object());
}

const Registration kReg{"verify", [](CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "verify",
      "Run a verification study: operators x formulas x kernels x fields x layouts x refinement\n"
      "paths x levels; write DIR/results.csv and DIR/results.json (docs/formats.md).\n"
      "Sample: sphv verify --study quick --check --out results/quick");
  auto o = std::make_shared<VerifyOptions>();
  cmd->add_option("--study", o->study, "quick | default | full | a JSON study file")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output directory (created if missing)")->capture_default_str();
  cmd->add_flag("--check", o->check,
                "compare with the expectations from theory and the stored baselines; exit 4 on "
                "any failure, naming the case");
  cmd->add_flag("--update-baselines", o->update_baselines,
                "rewrite the study's baseline file and print what moved");
  cmd->add_option("--baselines", o->baselines, "baseline directory")->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress bar, tables or check summary");
  cmd->add_flag("--no-tables", o->no_tables, "no per-case convergence tables on stdout");
  cmd->add_flag("--all-checks", o->all_checks,
                "print every check outcome (PASS and FAIL), not only failures");
  cmd->add_option("--print-study", o->print_study, "print a built-in study document and exit");
  cmd->add_flag("--profile", o->profile,
                "print the slowest cases and the time by case kind (every case's time is in "
                "results.json run.case_seconds); for ranks or --merge, each part's time and the merge's");
  cmd->add_option("--shard", o->shard,
                  "run part K of N (K/N, e.g. 2/4: job arrays, GNU parallel) into --out/shard.json; "
                  "cases sharing geometry stay together, parts balanced by estimated cost");
  cmd->add_option("--merge", o->merge,
                  "judge and write the whole study from the --shard output folders DIR... (all N of "
                  "them): the same tables, byte for byte, as one run");
  // Developer option (hidden: empty group): run with a deliberately wrong
  // formula to prove the checks fail (harness/mutants.hpp, tests/verify.cmake).
  cmd->add_option("--mutate", o->mutate, "developer: deliberately wrong formula")->group("");
  // Another code's operators (docs/formats.md §10.5).
  cmd->add_option("--external", o->external.command,
                  "run CMD per case and level instead of sphv's formulas, then score its values.csv; "
                  "placeholders {particles} {values} {request} {kernel} {h} {operator} {dim}");
  cmd->add_option("--jobs", o->external.jobs, "--external: calls at once")->capture_default_str();
  cmd->add_option("--timeout", o->external.timeout, "--external: seconds per call")->capture_default_str();
  cmd->add_option("--operator", o->external.operators, "--external: only these operators (repeatable)");
  cmd->add_option("--name", o->external.score.name, "--external: the formula is external:NAME")
      ->capture_default_str();
  cmd->add_option("--expect", o->external.score.expect, "--external: a declared check (repeatable)");
  cmd->add_option("--checks", o->external.score.checks_file, "--external: a JSON file of declared checks");
  cmd->add_option("--baseline", o->external.score.baseline, "--external: a baseline file");
  cmd->callback([o] { run(*o); });
}};

const ListTopicRegistration kStudies{"studies", "built-in verification studies (sphv verify --study)",
                                     [](std::ostream& out) {
                                       for (const auto& n : builtin_study_names()) {
                                         const auto d = builtin_study(n);
                                         out << fmt::format("{:<8} {}\n", n,
                                                            d["description"].get<std::string>());
                                       }
                                     }};
const ListTopicRegistration kCases{"cases", "case kinds of verification studies",
                                   [](std::ostream& out) {
                                     for (const auto* k : case_kinds())
                                       out << fmt::format("{:<11} {}\n", k->name, k->description);
                                   }};
const ListTopicRegistration kChecks{"checks", "theory checks of sphv verify --check, with their sources",
                                    [](std::ostream& out) {
                                      for (const auto& c : theory_checks()) {
                                        out << fmt::format("{}\n  {}\n  source: {}\n", c.id,
                                                           c.statement, c.source);
                                        if (!c.premise.empty())
                                          out << fmt::format("  judged when: {}\n", c.premise);
                                      }
                                    }};
const ListTopicRegistration kFields{"fields", "built-in manufactured solutions (2D; 3D analogues)",
                                    [](std::ostream& out) {
                                      for (const auto& f : builtin_fields(2))
                                        out << fmt::format("{:<14} {:<44} {}\n", f.name, f.expr, f.why);
                                    }};

}  // namespace
}  // namespace sphv::cli
