#pragma once
// A study run in parts (docs/formats.md §4.3): `sphv verify --shard K/N`
// runs part K of partition_cases(study, N) and writes DIR/shard.json, its
// rows without checks; `sphv verify --merge DIR...` puts the N parts together
// and judges them as one run; `mpirun -n R sphv verify` does both in one go
// (the ranks take groups of cases from a shared counter, rank 0 merges). The
// merged table is the same, byte for byte, as one run's: rows are stored
// losslessly (JSON numbers read back to the same doubles) and put back in
// study order, and everything computed from them (observed orders, fits,
// checks) is computed after the merge, from all of them.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/runner.hpp"
#include "harness/study.hpp"

namespace sphv::harness {

/// `--shard K/N`: part `index` (1-based) of `count`.
struct ShardSpec {
  int index = 1, count = 1;
  bool valid() const { return count >= 1 && index >= 1 && index <= count; }
};
/// Parses "K/N" (1 <= K <= N); throws std::invalid_argument naming the problem.
ShardSpec parse_shard(const std::string& text);

/// What identifies a study's cases (FNV-1a of its document and case names):
/// shards of different studies, or of a changed study file, do not merge.
std::string study_digest(const Study& study);

/// The shard document of part `shard` of `study` (format "sphv-shard", version 1).
nlohmann::json shard_json(const Study& study, ShardSpec shard, const StudyRun& run);

/// Which cases a part holds: the fixed partition_cases split (`--shard K/N`),
/// or whichever groups a rank took from the shared counter (MPI ranks,
/// RunOptions::next_group).
enum class PartAssignment { partition, dynamic };

/// One part's rows, by case (as a shard document holds them).
struct ShardPart {
  ShardSpec spec;
  double seconds = 0.0, geometry_seconds = 0.0;
  std::vector<std::size_t> cases;            ///< study indices, in study order
  std::vector<double> case_seconds;          ///< per entry of `cases`
  std::vector<std::vector<ResultRow>> rows;  ///< per entry of `cases`
};

/// A shard document's part, checked to be of this study (format, digest,
/// 1 <= K <= N, every case one of the study's); throws StudyError naming
/// `origin` and the problem.
ShardPart read_part(const Study& study, const nlohmann::json& shard, const std::string& origin);
/// A run's rows as part `spec` without a round trip through JSON (rank 0's
/// own part under MPI): the same rows read_part gives from shard_json.
ShardPart part_of_run(StudyRun run, ShardSpec spec);
/// merge_shards on parts already read.
StudyRun merge_parts(const Study& study, std::vector<ShardPart> parts, const std::vector<std::string>& origins,
                     PartAssignment assignment);

/// The rows of every shard, checked to be the N distinct parts of this
/// study (same digest, N and each K in 1..N once, every case's rows present
/// exactly once and, for PartAssignment::partition, in the part the
/// partition puts it in), in study order with observed orders filled and
/// each row's field properties taken from its case. Throws StudyError
/// naming the shard (`origins[i]`: a file name, or "rank R") and the problem.
StudyRun merge_shards(const Study& study, const std::vector<nlohmann::json>& shards,
                      const std::vector<std::string>& origins,
                      PartAssignment assignment = PartAssignment::partition);

/// Reads DIR/shard.json; throws StudyError for a missing or malformed file.
nlohmann::json read_shard(const std::filesystem::path& dir);

}  // namespace sphv::harness
