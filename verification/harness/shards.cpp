#include "harness/shards.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace sphv::harness {

namespace {

constexpr const char* kFormat = "sphv-shard";
constexpr int kVersion = 1;

/// JSON has no NaN or infinity: a non-finite double is stored as null.
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
double number_of(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

/// Every column of a row except the observed order (recomputed after the
/// merge) and the field properties: whether the row carries its case's
/// (projection rows carry none: their field is a quantity, not field_expr).
nlohmann::json row_json(const ResultRow& r) {
  return {{"case", r.case_name}, {"op", r.op},         {"formula", r.formula}, {"kernel", r.kernel},
          {"field", r.field},    {"layout", r.layout}, {"jitter", number(r.jitter)}, {"path", r.path},
          {"level", r.level},    {"n", r.n_particles}, {"dx", number(r.dx)},   {"h", number(r.h)},
          {"h_over_dx", number(r.h_over_dx)},          {"region", r.region},   {"norm", r.norm},
          {"error", number(r.error)},                  {"dim", r.dim},         {"band", r.band},
          {"field_expr", r.field_expr}, {"has_field_properties", r.field_properties != nullptr}};
}

ResultRow row_of(const nlohmann::json& j, const std::string& study) {
  ResultRow r;
  r.study = study;
  r.case_name = j.at("case").get<std::string>();
  r.op = j.at("op").get<std::string>();
  r.formula = j.at("formula").get<std::string>();
  r.kernel = j.at("kernel").get<std::string>();
  r.field = j.at("field").get<std::string>();
  r.layout = j.at("layout").get<std::string>();
  r.jitter = number_of(j.at("jitter"));
  r.path = j.at("path").get<std::string>();
  r.level = j.at("level").get<int>();
  r.n_particles = j.at("n").get<std::size_t>();
  r.dx = number_of(j.at("dx"));
  r.h = number_of(j.at("h"));
  r.h_over_dx = number_of(j.at("h_over_dx"));
  r.region = j.at("region").get<std::string>();
  r.norm = j.at("norm").get<std::string>();
  r.error = number_of(j.at("error"));
  r.dim = j.at("dim").get<int>();
  r.band = j.at("band").get<bool>();
  r.field_expr = j.at("field_expr").get<std::string>();
  return r;
}

}  // namespace

ShardSpec parse_shard(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("--shard '" + text + "': " + why + " (expected K/N with 1 <= K <= N, e.g. 2/4)");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw bad("no '/'");
  // A whole number and nothing else (no sign, no spaces, no trailing text).
  auto whole = [&](std::size_t begin, std::size_t end, int& out) {
    const char* first = text.data() + begin;
    const char* last = text.data() + end;
    const auto r = std::from_chars(first, last, out);
    if (first == last || *first == '-' || r.ec != std::errc() || r.ptr != last)
      throw bad("K and N must be whole numbers");
  };
  ShardSpec s;
  whole(0, slash, s.index);
  whole(slash + 1, text.size(), s.count);
  if (!s.valid()) throw bad("out of range");
  return s;
}

std::string study_digest(const Study& study) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bit
  auto feed = [&h](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator
    h *= 1099511628211ull;
  };
  feed(study.name);
  feed(study.source.dump());
  for (const auto& c : study.cases) feed(c.name());
  return fmt::format("{:016x}", h);
}

nlohmann::json shard_json(const Study& study, ShardSpec shard, const StudyRun& run) {
  if (run.row_case.size() != run.rows.size()) throw std::logic_error("shard_json: rows without their cases");
  nlohmann::json cases = nlohmann::json::array();  // [{index, name, rows}], in study order
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    const std::size_t i = run.row_case[k];
    if (cases.empty() || cases.back()["index"].get<std::size_t>() != i)
      cases.push_back({{"index", i},
                       {"name", study.cases.at(i).name()},
                       {"seconds", i < run.case_seconds.size() ? run.case_seconds[i] : 0.0},
                       {"rows", nlohmann::json::array()}});
    cases.back()["rows"].push_back(row_json(run.rows[k]));
  }
  return {{"format", kFormat},           {"version", kVersion},
          {"study", study.name},         {"study_digest", study_digest(study)},
          {"study_cases", study.cases.size()}, {"shard", shard.index},
          {"shards", shard.count},       {"seconds", run.seconds},
          {"geometry_seconds", run.geometry_seconds}, {"cases", std::move(cases)}};
}

nlohmann::json read_shard(const std::filesystem::path& dir) {
  const auto file = dir / "shard.json";
  std::ifstream in(file);
  if (!in) throw StudyError(file.string() + ": cannot open (is " + dir.string() + " a --shard K/N output folder?)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw StudyError(file.string() + ": not valid JSON: " + e.what());
  }
}

ShardPart read_part(const Study& study, const nlohmann::json& j, const std::string& where) {
  auto fail = [&](const std::string& what) { return StudyError(fmt::format("{}: {}", where, what)); };
  ShardPart part;
  try {
    if (j.value("format", "") != kFormat || j.value("version", 0) != kVersion)
      throw fail(fmt::format("not a shard file (format \"{}\" version {} expected)", kFormat, kVersion));
    const std::string digest = study_digest(study);
    if (j.at("study").get<std::string>() != study.name || j.at("study_digest").get<std::string>() != digest)
      throw fail(fmt::format("a shard of study '{}' (digest {}), not of '{}' ({}): run every shard and the "
                             "merge on the same study",
                             j.at("study").get<std::string>(), j.at("study_digest").get<std::string>(),
                             study.name, digest));
    part.spec = {j.at("shard").get<int>(), j.at("shards").get<int>()};
    if (!part.spec.valid())
      throw fail(fmt::format("shard {}/{}: K/N needs 1 <= K <= N", part.spec.index, part.spec.count));
    part.seconds = j.at("seconds").get<double>();
    part.geometry_seconds = j.value("geometry_seconds", 0.0);
    for (const auto& cj : j.at("cases")) {
      const auto i = cj.at("index").get<std::size_t>();
      if (i >= study.cases.size() || cj.at("name").get<std::string>() != study.cases[i].name())
        throw fail(fmt::format("case {} '{}' is not the study's", i, cj.at("name").get<std::string>()));
      part.cases.push_back(i);
      part.case_seconds.push_back(cj.value("seconds", 0.0));
      auto& rows = part.rows.emplace_back();
      for (const auto& rj : cj.at("rows")) {
        ResultRow r = row_of(rj, study.name);
        if (rj.at("has_field_properties").get<bool>()) r.field_properties = study.cases[i].field_properties;
        rows.push_back(std::move(r));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("malformed shard: ") + e.what());
  }
  return part;
}

ShardPart part_of_run(StudyRun run, ShardSpec spec) {
  if (run.row_case.size() != run.rows.size()) throw std::logic_error("part_of_run: rows without their cases");
  ShardPart part;
  part.spec = spec;
  part.seconds = run.seconds;
  part.geometry_seconds = run.geometry_seconds;
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    const std::size_t i = run.row_case[k];
    if (part.cases.empty() || part.cases.back() != i) {
      part.cases.push_back(i);
      part.case_seconds.push_back(i < run.case_seconds.size() ? run.case_seconds[i] : 0.0);
      part.rows.emplace_back();
    }
    part.rows.back().push_back(std::move(run.rows[k]));
  }
  return part;
}

namespace {

/// Throws unless every case has rows, from the part the assignment allows.
void check_assignment(const Study& study, const std::vector<int>& case_shard, int count,
                      PartAssignment assignment) {
  if (assignment == PartAssignment::dynamic) {
    for (std::size_t i = 0; i < study.cases.size(); ++i)
      if (case_shard[i] == 0)
        throw StudyError(fmt::format("--merge: case '{}' has no rows (no rank ran it)", study.cases[i].name()));
    return;
  }
  const auto parts = partition_cases(study, count);
  for (std::size_t k = 0; k < parts.size(); ++k)
    for (std::size_t i : parts[k])
      if (case_shard[i] != static_cast<int>(k) + 1)
        throw StudyError(case_shard[i] == 0
                             ? fmt::format("--merge: case '{}' has no rows (shard {}/{} should have run it)",
                                           study.cases[i].name(), k + 1, count)
                             : fmt::format("--merge: case '{}' came from shard {}, the partition puts it in {}/{}",
                                           study.cases[i].name(), case_shard[i], k + 1, count));
}

}  // namespace

StudyRun merge_parts(const Study& study, std::vector<ShardPart> parts, const std::vector<std::string>& origins,
                     PartAssignment assignment) {
  if (parts.empty()) throw StudyError("--merge: no shards");
  std::vector<std::vector<ResultRow>> per_case(study.cases.size());
  StudyRun out;
  out.case_seconds.assign(study.cases.size(), 0.0);
  std::vector<int> case_shard(study.cases.size(), 0);
  std::set<int> seen;
  const int count = parts.front().spec.count;
  out.part_seconds.assign(static_cast<std::size_t>(count), 0.0);
  for (std::size_t s = 0; s < parts.size(); ++s) {
    ShardPart& p = parts[s];
    auto fail = [&](const std::string& what) { return StudyError(fmt::format("{}: {}", origins.at(s), what)); };
    const auto [k, n] = p.spec;
    if (n != count) throw fail(fmt::format("is part of {} shards, the others of {}", n, count));
    if (!seen.insert(k).second) throw fail(fmt::format("shard {}/{} appears twice", k, n));
    out.seconds += p.seconds;
    out.geometry_seconds += p.geometry_seconds;
    out.part_seconds.at(static_cast<std::size_t>(k - 1)) = p.seconds;
    for (std::size_t c = 0; c < p.cases.size(); ++c) {
      const std::size_t i = p.cases[c];
      if (case_shard[i] != 0)
        throw fail(fmt::format("case '{}' is also in shard {}", study.cases[i].name(), case_shard[i]));
      case_shard[i] = k;
      out.case_seconds[i] = p.case_seconds[c];
      per_case[i] = std::move(p.rows[c]);
    }
  }
  if (static_cast<int>(seen.size()) != count) {
    std::string missing;
    for (int k = 1; k <= count; ++k)
      if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    throw StudyError(fmt::format("--merge: shards {} of {} are missing", missing, count));
  }
  check_assignment(study, case_shard, count, assignment);
  for (std::size_t i = 0; i < per_case.size(); ++i) {
    out.row_case.insert(out.row_case.end(), per_case[i].size(), i);
    out.rows.insert(out.rows.end(), std::make_move_iterator(per_case[i].begin()),
                    std::make_move_iterator(per_case[i].end()));
  }
  fill_observed_orders(out.rows);
  return out;
}

StudyRun merge_shards(const Study& study, const std::vector<nlohmann::json>& shards,
                      const std::vector<std::string>& origins, PartAssignment assignment) {
  std::vector<ShardPart> parts;
  for (std::size_t s = 0; s < shards.size(); ++s) parts.push_back(read_part(study, shards[s], origins.at(s)));
  return merge_parts(study, std::move(parts), origins, assignment);
}

}  // namespace sphv::harness
