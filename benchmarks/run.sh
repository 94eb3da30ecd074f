#!/usr/bin/env bash
# The one benchmark runner: builds the Google Benchmark binaries in Release,
# runs each at every thread count of THREADS (default 1 and 2) with a fixed
# protocol and writes
#
#   reports/benchmarks/<binary>-<T>t.json             every run at T OpenMP
#                                                     threads, compare.py-readable
#   reports/benchmarks/complexity/<binary>-<T>t.json  the ->Complexity fits (_BigO,
#                                                     _RMS rows), kept apart for
#                                                     dashboard importers
#   reports/benchmarks/summary.json                   targets, ratios, exponents,
#                                                     parallel speedups
#                                                     (benchmarks/summarize.py)
#   reports/benchmarks/history/<stamp>/               earlier runs, moved there
#                                                     before a new run (the
#                                                     dashboard's history)
#
# One file per binary and thread count: each is one Google Benchmark run, so
# `python3 /usr/share/benchmark/compare.py benchmarks OLD.json NEW.json`
# compares like with like, and benchmarks/compare.sh OLD_DIR NEW_DIR does it
# for every binary and thread count. The dashboard reads the thread count
# from each file's context (older single-file runs, bench_<binary>.json,
# still load there).
#
# Protocol: REPETITIONS=3 repetitions of at least MIN_TIME=0.5 s each (the
# JSON holds every repetition and its mean/median/stddev/cv). The JSON
# context records the checkout's commit (and whether it had local changes),
# compiler, flags, build type, omp_num_threads and the load average at the
# start of each binary's run.
#
# Usage:   benchmarks/run.sh [BUILD_DIR]        (default build/bench)
# Env:     THREADS (OpenMP thread counts, default "1 2"; each run sets
#          OMP_NUM_THREADS itself), REPETITIONS, MIN_TIME, JOBS (build,
#          default 2), SPHV_COMMIT (only for a tree exported without .git),
#          FILTER (a --benchmark_filter regex for every binary),
#          OUT (output directory, default reports/benchmarks),
#          SKIP_COMPLEXITY=1, TIMEOUT (seconds per binary, default 3600:
#          bench_solvers alone takes ~20 min at 3 repetitions, its 3D direct
#          solves ~50 s each), BINARIES (the binaries to run, default all
#          four; "" runs only the complexity passes),
#          CLOCK (summarize.py --clock: auto, real or cpu; default auto)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="${1:-$root/build/bench}"
reps="${REPETITIONS:-3}"
min_time="${MIN_TIME:-0.5}"
thread_counts="${THREADS:-1 2}"
jobs="${JOBS:-2}"
filter="${FILTER:-.}"
timeout_s="${TIMEOUT:-3600}"
out="${OUT:-$root/reports/benchmarks}"
read -r -a binaries <<< "${BINARIES-bench_neighbors bench_operators bench_assembly bench_solvers}"

die() { echo "run.sh: $*" >&2; exit 1; }

for t in $thread_counts; do
  [[ "$t" =~ ^[1-9][0-9]*$ ]] || die "THREADS must be positive integers, got '$t'"
done
if [[ -f "$build/CMakeCache.txt" ]]; then
  bt="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
  [[ "$bt" == "Release" ]] || die "$build is a '$bt' build; benchmarks need Release"
else
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSPHV_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$build" -j "$jobs" --target sphv_benchmarks >/dev/null

if commit="$(git -C "$root" rev-parse HEAD 2>/dev/null)"; then
  dirty=0
  # The reports (which this script rewrites) do not count as local changes.
  [[ -z "$(git -C "$root" status --porcelain --untracked-files=no -- . ':!reports')" ]] || dirty=1
else
  # An exported tree (git archive HEAD | tar -x), e.g. to measure exactly a
  # commit while others edit the checkout: say which commit it is.
  commit="${SPHV_COMMIT:?not a git checkout: set SPHV_COMMIT to the exported commit}"
  dirty=exported
fi
echo "run.sh: commit $commit (local changes: $dirty), threads: $thread_counts"

mkdir -p "$out/complexity"
# Keep the history the dashboard plots (one point per run): the previous
# run's files move to history/<its time stamp>/ before this run replaces them.
if compgen -G "$out/bench_*.json" >/dev/null; then
  newest="$(ls -t "$out"/bench_*.json | head -n 1)"
  prev="$out/history/$(date -u -r "$newest" +%Y%m%dT%H%M%SZ)"
  mkdir -p "$prev"
  mv "$out"/bench_*.json "$prev"/
  echo "run.sh: previous run kept in ${prev#$root/}"
fi
run() {  # threads, binary, output file, extra args...
  local threads="$1" bin="$2" dest="$3"
  shift 3
  local tmp="$dest.tmp.$$"
  local load context
  load="$(cut -d' ' -f1-3 /proc/loadavg | tr ' ' '/')"
  context="sphv_commit=$commit,sphv_dirty=$dirty,omp_num_threads=$threads,load_average_1_5_15=$load"
  context+=",protocol=repetitions-$reps-min-time-${min_time}s"
  if ! OMP_NUM_THREADS="$threads" timeout "$timeout_s" "$build/benchmarks/$bin" \
      --benchmark_filter="$filter" --benchmark_out="$tmp" --benchmark_out_format=json \
      --benchmark_context="$context" --benchmark_display_aggregates_only=true "$@"; then
    rm -f "$tmp"
    die "$bin ($threads threads) failed or exceeded ${timeout_s}s; $dest left unchanged"
  fi
  if [[ ! -s "$tmp" ]]; then  # FILTER matched none of this binary's benchmarks
    rm -f "$tmp"
    return
  fi
  mv "$tmp" "$dest"  # never a half-written report
}

start=$SECONDS
for t in $thread_counts; do
  for bin in "${binaries[@]}"; do
    echo "== $bin, $t thread(s), load $(cut -d' ' -f1 /proc/loadavg)"
    run "$t" "$bin" "$out/$bin-${t}t.json" --benchmark_repetitions="$reps" \
      --benchmark_min_time="$min_time"
  done
  if [[ "${SKIP_COMPLEXITY:-0}" != 1 ]]; then
    # One quick pass of the size series with ->Complexity(oN); solvers are
    # left out (their sizes are capped per solver; summary.json fits them).
    for bin in bench_neighbors bench_operators bench_assembly; do
      echo "== $bin (complexity), $t thread(s)"
      run "$t" "$bin" "$out/complexity/$bin-${t}t.json" --sphv_complexity \
        --benchmark_repetitions=1 --benchmark_min_time=0.05
    done
  fi
done
if compgen -G "$out/bench_*.json" >/dev/null; then  # not after complexity passes alone
  /usr/bin/python3 "$here/summarize.py" --clock "${CLOCK:-auto}" "$out"
fi
echo "run.sh: done in $((SECONDS - start)) s; JSON in $out"
