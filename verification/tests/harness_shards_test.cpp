// A study in parts (harness/shards.hpp): the partition keeps every case once
// and every geometry group whole, and a merge refuses what is not the whole.
// (That the merged tables equal one run's, byte for byte, is checked on the
// real quick study by ctest verify.shards_merge_to_one_run.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "harness/runner.hpp"
#include "harness/shards.hpp"
#include "harness/study.hpp"

namespace sphv::harness {
namespace {

/// What makes two cases share their levels' particles: dimension, kernel,
/// layout (jitter, seed, band) and path with its levels.
std::string geometry_of(const CaseSpec& c) {
  return fmt::format("{}|{}|{}|{}|{}|{}|{}|{}", c.dim, kernel_name(c.kernel), c.layout.name, c.layout.jitter,
                     c.layout.seed, c.layout.band, c.path.label(), fmt::join(c.path.cells, ","));
}

TEST(PartitionCases, EveryCaseOnceAndGroupsWhole) {
  const Study study = load_study("quick");
  for (int parts : {1, 2, 3, 7}) {
    SCOPED_TRACE(parts);
    const auto p = partition_cases(study, parts);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(parts));
    std::vector<int> owner(study.cases.size(), -1);
    for (int k = 0; k < parts; ++k) {
      EXPECT_TRUE(std::is_sorted(p[k].begin(), p[k].end()));
      for (std::size_t i : p[k]) {
        EXPECT_EQ(owner[i], -1) << "case " << i << " in two parts";
        owner[i] = k;
      }
    }
    EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0);
    std::map<std::string, int> group_part;
    for (std::size_t i = 0; i < study.cases.size(); ++i) {
      const auto [it, fresh] = group_part.emplace(geometry_of(study.cases[i]), owner[i]);
      if (!fresh) {
        EXPECT_EQ(it->second, owner[i]) << study.cases[i].name() << ": its geometry group is split";
      }
    }
    EXPECT_EQ(partition_cases(study, parts), p);  // deterministic
  }
  // More parts than groups: the extra parts are empty, nothing is lost.
  const auto many = partition_cases(study, 100000);
  std::size_t total = 0;
  for (const auto& part : many) total += part.size();
  EXPECT_EQ(total, study.cases.size());
}

TEST(ParseShard, AcceptsKOverNOnly) {
  EXPECT_EQ(parse_shard("2/4").index, 2);
  EXPECT_EQ(parse_shard("2/4").count, 4);
  for (const char* bad : {"0/2", "3/2", "2", "a/2", "1/b", "1/2x", "-1/2", "/2", "1/"})
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
}

TEST(MergeShards, RefusesWhatIsNotTheWhole) {
  const Study study = load_study("quick");
  StudyRun empty;
  const auto one = shard_json(study, {1, 2}, empty);
  // Part 2 of 2 is missing; part 1 (empty here) cannot hold its cases either.
  EXPECT_THROW(merge_shards(study, {one}, {"a"}), StudyError);
  EXPECT_THROW(merge_shards(study, {one, one}, {"a", "b"}), StudyError);  // the same part twice
  nlohmann::json other = one;
  other["study_digest"] = "0000000000000000";
  EXPECT_THROW(merge_shards(study, {other}, {"a"}), StudyError);
  EXPECT_THROW(merge_shards(study, {nlohmann::json::object()}, {"a"}), StudyError);
}

/// The quick study's 2D gradient cases of its first `groups` geometry
/// groups: a study of several groups that runs in a second.
Study few_groups(std::size_t groups) {
  const Study quick = load_study("quick");
  Study small = quick;
  small.cases.clear();
  std::vector<std::string> kept;
  for (const auto& c : quick.cases) {
    if (c.dim != 2 || c.op != "gradient") continue;
    const std::string g = geometry_of(c);
    if (std::find(kept.begin(), kept.end(), g) == kept.end()) {
      if (kept.size() == groups) continue;
      kept.push_back(g);
    }
    small.cases.push_back(c);
  }
  return small;
}

/// A rank's share of a shared counter that deals ticket t to rank t % ranks.
std::function<long()> every_other(int rank, int ranks) {
  auto next = std::make_shared<long>(rank);
  return [next, ranks] {
    const long t = *next;
    *next += ranks;
    return t;
  };
}

void expect_same_rows(const StudyRun& a, const StudyRun& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(a.row_case, b.row_case);
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    const ResultRow &x = a.rows[k], &y = b.rows[k];
    EXPECT_EQ(x.case_name, y.case_name);
    EXPECT_EQ(x.level, y.level);
    EXPECT_EQ(x.region + x.norm, y.region + y.norm);
    // Same bits (NaN included): the rows travel through JSON losslessly.
    EXPECT_EQ(std::memcmp(&x.error, &y.error, sizeof(double)), 0) << x.case_name << " level " << x.level;
    EXPECT_EQ(x.observed_order.has_value(), y.observed_order.has_value());
    if (x.observed_order && y.observed_order) {
      EXPECT_EQ(std::memcmp(&*x.observed_order, &*y.observed_order, sizeof(double)), 0);
    }
  }
}

TEST(RunStudy, RanksTakingGroupsFromACounterGiveOneRunsRows) {
  const Study study = few_groups(4);
  std::set<std::string> groups;
  for (const auto& c : study.cases) groups.insert(geometry_of(c));
  ASSERT_EQ(groups.size(), 4u);  // so that both ranks get some
  const StudyRun whole = run_study(study);
  RunOptions a, b;
  a.next_group = every_other(0, 2);
  b.next_group = every_other(1, 2);
  const StudyRun ra = run_study(study, a), rb = run_study(study, b);
  EXPECT_FALSE(ra.rows.empty());
  EXPECT_FALSE(rb.rows.empty());
  EXPECT_EQ(ra.rows.size() + rb.rows.size(), whole.rows.size());
  const auto ja = shard_json(study, {1, 2}, ra), jb = shard_json(study, {2, 2}, rb);
  expect_same_rows(merge_shards(study, {jb, ja}, {"rank 1", "rank 0"}, PartAssignment::dynamic), whole);
  // Rank 0's own part without the JSON round trip merges to the same rows.
  std::vector<ShardPart> parts;
  parts.push_back(part_of_run(ra, {1, 2}));
  parts.push_back(read_part(study, jb, "rank 1"));
  expect_same_rows(merge_parts(study, std::move(parts), {"rank 0", "rank 1"}, PartAssignment::dynamic), whole);
  // A rank that took no ticket leaves the other rank's skipped groups unrun.
  RunOptions none;
  none.next_group = [] { return -1L; };
  const auto jn = shard_json(study, {2, 2}, run_study(study, none));
  EXPECT_THROW(merge_shards(study, {ja, jn}, {"rank 0", "rank 1"}, PartAssignment::dynamic), StudyError);
  // Every ticket to one rank is a one-rank run.
  RunOptions all;
  all.next_group = every_other(0, 1);
  expect_same_rows(run_study(study, all), whole);
}

TEST(MergeShards, RefusesAShardNumberOutsideOneToN) {
  const Study study = few_groups(1);
  const auto whole = shard_json(study, {1, 1}, run_study(study));
  EXPECT_NO_THROW(merge_shards(study, {whole}, {"a"}));
  for (const auto& [k, n] : std::vector<std::pair<int, int>>{{0, 1}, {2, 1}, {-1, 1}, {1, 0}}) {
    nlohmann::json bad = whole;
    bad["shard"] = k;
    bad["shards"] = n;
    for (auto assignment : {PartAssignment::partition, PartAssignment::dynamic}) {
      try {
        merge_shards(study, {bad}, {"a"}, assignment);
        ADD_FAILURE() << k << "/" << n << " merged";
      } catch (const StudyError& e) {
        EXPECT_NE(std::string(e.what()).find("1 <= K <= N"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(StudyDigest, ChangesWithTheCases) {
  const Study quick = load_study("quick");
  Study fewer = quick;
  fewer.cases.pop_back();
  EXPECT_EQ(study_digest(quick), study_digest(load_study("quick")));
  EXPECT_NE(study_digest(quick), study_digest(fewer));
}

}  // namespace
}  // namespace sphv::harness
