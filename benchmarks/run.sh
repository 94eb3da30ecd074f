#!/usr/bin/env bash
# The one benchmark runner (issue #5): builds the Google Benchmark binaries
# in Release, runs each with a fixed protocol and writes
#
#   reports/benchmarks/<binary>.json             every run, compare.py-readable
#   reports/benchmarks/complexity/<binary>.json  the ->Complexity fits (_BigO,
#                                                _RMS rows), kept apart for
#                                                dashboard importers
#   reports/benchmarks/summary.json              targets, ratios, exponents
#                                                (benchmarks/summarize.py)
#   reports/benchmarks/history/<stamp>/          earlier runs, moved there
#                                                before a new run (the
#                                                dashboard's history)
#
# Protocol: REPETITIONS=3 repetitions of at least MIN_TIME=0.5 s each (the
# JSON holds every repetition and its mean/median/stddev/cv), OpenMP threads =
# OMP_NUM_THREADS (default: all cores). The JSON context records the
# checkout's commit (and whether it had local changes), compiler, flags,
# build type, threads and the load average at the start.
#
# Usage:   benchmarks/run.sh [BUILD_DIR]        (default build/bench)
# Env:     REPETITIONS, MIN_TIME, OMP_NUM_THREADS, JOBS (build, default 2),
#          SPHV_COMMIT (only for a tree exported without .git),
#          FILTER (a --benchmark_filter regex for every binary),
#          OUT (output directory, default reports/benchmarks),
#          SKIP_COMPLEXITY=1, TIMEOUT (seconds per binary, default 900)
# Compare two runs:  python3 /usr/share/benchmark/compare.py benchmarks OLD.json NEW.json
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="${1:-$root/build/bench}"
reps="${REPETITIONS:-3}"
min_time="${MIN_TIME:-0.5}"
threads="${OMP_NUM_THREADS:-$(nproc)}"
jobs="${JOBS:-2}"
filter="${FILTER:-.}"
timeout_s="${TIMEOUT:-900}"
out="${OUT:-$root/reports/benchmarks}"
binaries=(bench_neighbors bench_operators bench_assembly bench_solvers)

die() { echo "run.sh: $*" >&2; exit 1; }

if [[ -f "$build/CMakeCache.txt" ]]; then
  bt="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
  [[ "$bt" == "Release" ]] || die "$build is a '$bt' build; benchmarks need Release"
else
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSPHV_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$build" -j "$jobs" --target sphv_benchmarks >/dev/null

if commit="$(git -C "$root" rev-parse HEAD 2>/dev/null)"; then
  dirty=0
  [[ -z "$(git -C "$root" status --porcelain --untracked-files=no)" ]] || dirty=1
else
  # An exported tree (git archive HEAD | tar -x), e.g. to measure exactly a
  # commit while others edit the checkout: say which commit it is.
  commit="${SPHV_COMMIT:?not a git checkout: set SPHV_COMMIT to the exported commit}"
  dirty=exported
fi
load="$(cut -d' ' -f1-3 /proc/loadavg | tr ' ' '/')"
context="sphv_commit=$commit,sphv_dirty=$dirty,omp_num_threads=$threads,load_average_1_5_15=$load"
context+=",protocol=repetitions-$reps-min-time-${min_time}s"
echo "run.sh: commit $commit (local changes: $dirty), $threads threads, load $load"

mkdir -p "$out/complexity"
# Keep the history the dashboard plots (one point per run): the previous
# run's files move to history/<its time stamp>/ before this run replaces them.
if compgen -G "$out/bench_*.json" >/dev/null; then
  prev="$out/history/$(date -u -r "$out/bench_neighbors.json" +%Y%m%dT%H%M%SZ 2>/dev/null || date -u +%Y%m%dT%H%M%SZ)"
  mkdir -p "$prev"
  mv "$out"/bench_*.json "$prev"/
  echo "run.sh: previous run kept in ${prev#$root/}"
fi
export OMP_NUM_THREADS="$threads"
run() {  # binary, output file, extra args...
  local bin="$1" dest="$2"
  shift 2
  local tmp="$dest.tmp.$$"
  if ! timeout "$timeout_s" "$build/benchmarks/$bin" --benchmark_filter="$filter" \
      --benchmark_out="$tmp" --benchmark_out_format=json --benchmark_context="$context" \
      --benchmark_display_aggregates_only=true "$@"; then
    rm -f "$tmp"
    die "$bin failed or exceeded ${timeout_s}s; $dest left unchanged"
  fi
  mv "$tmp" "$dest"  # never a half-written report
}

start=$SECONDS
for bin in "${binaries[@]}"; do
  echo "== $bin"
  run "$bin" "$out/$bin.json" --benchmark_repetitions="$reps" --benchmark_min_time="$min_time"
done
if [[ "${SKIP_COMPLEXITY:-0}" != 1 ]]; then
  # One quick pass of the size series with ->Complexity(oN); solvers are
  # left out (their sizes are capped per solver; summary.json fits them).
  for bin in bench_neighbors bench_operators bench_assembly; do
    echo "== $bin (complexity)"
    run "$bin" "$out/complexity/$bin.json" --sphv_complexity --benchmark_repetitions=1 \
      --benchmark_min_time=0.05
  done
fi
# One thread: CPU time is the work and survives other jobs' load (summarize.py).
clock=real
[[ "$threads" != 1 ]] || clock=cpu
/usr/bin/python3 "$here/summarize.py" --clock "$clock" "$out"
echo "run.sh: done in $((SECONDS - start)) s; JSON in $out"
