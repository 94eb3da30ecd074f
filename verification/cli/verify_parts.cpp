#include "cli/verify_parts.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "cli/command.hpp"
#include "sphv/atomic_file.hpp"
#include "sphv/parallel.hpp"

namespace sphv::cli {

using namespace sphv::harness;

void run_shard(const Study& study, ShardSpec shard, RunOptions ro, const std::string& out, bool quiet) {
  ro.only = partition_cases(study, shard.count)[static_cast<std::size_t>(shard.index - 1)];
  const std::filesystem::path dir(out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw StatusError(kExitError, fmt::format("cannot create --out {}: {}", out, ec.message()));
  if (!quiet)
    std::cerr << fmt::format("sphv verify: shard {}/{} of study '{}': {} of its {} cases -> {}\n", shard.index,
                             shard.count, study.name, ro.only.size(), study.cases.size(), dir.string());
  const StudyRun run = run_study(study, ro);
  AtomicFile f(dir / "shard.json");
  f.stream() << shard_json(study, shard, run).dump() << "\n";
  f.commit();
  std::cerr << fmt::format("sphv verify: shard {}/{}: {} rows in {:.1f} s; wrote {} (merge the {} shards with "
                           "sphv verify --study {} --merge DIR...)\n",
                           shard.index, shard.count, run.rows.size(), run.seconds,
                           (dir / "shard.json").string(), shard.count, study.name);
}

StudyRun merge_shard_dirs(const Study& study, const std::vector<std::string>& dirs) {
  std::vector<nlohmann::json> shards;
  std::vector<std::string> origins;
  try {
    for (const auto& d : dirs) {
      shards.push_back(read_shard(d));
      origins.push_back((std::filesystem::path(d) / "shard.json").string());
    }
    return merge_shards(study, shards, origins);
  } catch (const StudyError& e) {
    throw StatusError(kExitError, e.what());
  }
}

namespace {

bool uses_collective_solver(const CaseSpec& c) {
  const auto has = [](const std::string& s) {
    return s.find("petsc-") != std::string::npos || s.find("auto") != std::string::npos;
  };
  const std::string solver = c.params.contains("solver") && c.params["solver"].is_string()
                                 ? c.params["solver"].get<std::string>()
                                 : std::string();
  return c.op == "projection" && (has(c.formula) || has(solver));
}

}  // namespace

std::optional<StudyRun> run_across_ranks(const Study& study, RunOptions ro) {
  for (const auto& c : study.cases)
    if (uses_collective_solver(c))
      throw UsageError(fmt::format("mpirun -n {} sphv verify: case '{}' uses a PETSc or auto solver, which "
                                   "solves on every rank together while the ranks run different cases; "
                                   "run this study on one rank, or as --shard K/N jobs",
                                   parallel_size(), c.name()));
  const int ranks = parallel_size(), rank = parallel_rank();
  const ShardSpec part{rank + 1, ranks};
  // Each rank takes the next group when it finishes one: the estimate of a
  // group's cost orders the groups (largest first) but does not decide who
  // runs them, so no rank idles while another works through a misjudged one.
  StudyRun mine;
  {
    SharedCounter tickets;
    ro.next_group = [&tickets] { return tickets.next(); };
    mine = run_study(study, ro);
  }
  const auto t_merge = std::chrono::steady_clock::now();
  // Rank 0 keeps its own rows as they are; the others send theirs as shard
  // documents (lossless JSON, docs/formats.md §4.3).
  const std::vector<std::string> texts =
      gather_to_rank0(rank == 0 ? std::string() : shard_json(study, part, mine).dump());
  if (rank != 0) return std::nullopt;
  try {
    std::vector<ShardPart> parts;
    std::vector<std::string> origins;
    for (std::size_t r = 0; r < texts.size(); ++r) {
      origins.push_back("rank " + std::to_string(r));
      parts.push_back(r == 0 ? part_of_run(std::move(mine), part)
                             : read_part(study, nlohmann::json::parse(texts[r]), origins.back()));
    }
    StudyRun merged = merge_parts(study, std::move(parts), origins, PartAssignment::dynamic);
    merged.merge_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_merge).count();
    return merged;
  } catch (const StudyError& e) {
    throw StatusError(kExitError, e.what());
  }
}

}  // namespace sphv::cli
