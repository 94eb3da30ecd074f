#!/usr/bin/env bash
# Reproduces the README's solver tables (docs/method.md §8) from bench_solvers:
#
#   1. the projection at scale: assembly + setup + solve of the mirrored
#      boundary (Solve2D/mirror-<solver>/N, Solve3D/...) and of the thesis's
#      band on the same particles (Solve2D/band-<solver>/N): N fluid particles,
#      jitter 0.1, h/dx = 2, Wendland C2, Brookshaw rows;
#   2. the band formulation (the thesis's system, Solve2D/<solver>/N): the
#      largest N of 1024, 10^4, 10^5, 10^6 each solver reaches within
#      LIMIT seconds (default 60), a size being tried only when the one
#      before it converged within the limit.
#
# Each row carries the load average (uptime) at its start: on a shared
# machine, re-run on an idle one before quoting figures.
#
# Usage:  scripts/solver-table.sh [BUILD_DIR]     (default build/release; needs bench_solvers)
# Env:    LIMIT (seconds, default 60), SIZES_2D, SIZES_3D (fluid N of part 1, "none" for none;
#         default "10000 99856 1000000" and "10648 97336"; add 1000000 for
#         3D at 10^6, minutes), SOLVERS (part 2's solvers, default every
#         registered one), SKIP_BAND=1 (part 1 only), OMP_NUM_THREADS (default 1),
#         OUT (directory for the JSON files, default a temporary one)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="${1:-$root/build/release}"
bench="$build/benchmarks/bench_solvers"
limit="${LIMIT:-60}"
sizes2="${SIZES_2D:-10000 99856 1000000}"
sizes3="${SIZES_3D:-10648 97336}"
out="${OUT:-$(mktemp -d)}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
[[ -x "$bench" ]] || { echo "solver-table.sh: $bench not found (cmake --build $build --target bench_solvers)" >&2; exit 1; }
mkdir -p "$out"

# run NAME FILTER MAX_N: one repetition of the matching benchmarks into $out/NAME.json,
# with the load average and the peak resident set (/usr/bin/time -v) beside it.
run() {
  local name="$1" filter="$2" max_n="$3"
  uptime > "$out/$name.load"
  /usr/bin/time -v "$bench" --benchmark_filter="$filter" --benchmark_repetitions=1 \
    --benchmark_min_time=0.001 --sphv_max_n="$max_n" --benchmark_out="$out/$name.json" \
    --benchmark_out_format=json > "$out/$name.txt" 2> "$out/$name.time" || true
}

table() {  # the Markdown rows of every JSON file given
  /usr/bin/python3 - "$here" "$@" <<'EOF'
import json, sys
sys.path.insert(0, sys.argv.pop(1))
from gnu_time import peak_rss_kib
# assembly/setup/solve: the last timed run's parts; total: Google Benchmark's
# real time of that run (wall clock), cpu: its CPU time (one thread: what an
# idle machine's wall clock would be, roughly).
print("| family | N | unknowns | converged | iterations | assembly s | setup s | solve s | total s | cpu s | peak heap MB | peak RSS MB | load |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for path in sys.argv[1:]:
    try:
        runs = json.load(open(path))["benchmarks"]
    except (OSError, ValueError, KeyError):
        continue
    stem = path[:-5]
    load = open(stem + ".load").read().split("load average:")[-1].strip()
    rss = peak_rss_kib(open(stem + ".time").read())
    rss = f"{rss / 1024:.0f}" if rss is not None else "?"
    for b in runs:
        if b.get("run_type") != "iteration":
            continue
        fam, n = b["name"].split("/")[0:2], b["name"].split("/")[2]
        print(f"| {'/'.join(fam)} | {n} | {float(b.get('unknowns', n)):.0f} | {'yes' if b['converged'] else 'NO: ' + b.get('label', '')} "
              f"| {b['iterations']:.0f} | {b.get('assembly_s', 0):.2f} | {b['setup_s']:.2f} | {b['solve_s']:.2f} "
              f"| {b['real_time']:.2f} | {b['cpu_time']:.2f} | {b['peak_heap_bytes'] / 2**20:.0f} | {rss} | {load} |")
EOF
}

echo "## The projection at scale (assembly + setup + solve; $OMP_NUM_THREADS thread(s))"
files=()
[[ "$sizes2" == none ]] && sizes2=""
[[ "$sizes3" == none ]] && sizes3=""
for n in $sizes2; do
  run "scale2d-$n" "^Solve2D/(mirror|band)-.*/$n/" "$n"; files+=("$out/scale2d-$n.json")
done
for n in $sizes3; do
  run "scale3d-$n" "^Solve3D/mirror-petsc-gmres-hypre/$n/|^Solve3D/(mirror|band)-(cholmod|petsc-mumps)/$n/" "$n"
  files+=("$out/scale3d-$n.json")
done
[[ ${#files[@]} -gt 0 ]] && table "${files[@]}"

[[ "${SKIP_BAND:-0}" == 1 ]] && exit 0
echo
echo "## The band formulation: the largest N each solver reaches within $limit s"
solvers="${SOLVERS:-$("$build/verification/sphv" list solvers | awk '{print $1}')}"
files=()
for s in $solvers; do
  for n in 1024 10000 99856 1000000; do
    run "band-$s-$n" "^Solve2D/$s/$n/" "$n"
    files+=("$out/band-$s-$n.json")
    ok="$(/usr/bin/python3 -c "
import json, sys
try: b = [r for r in json.load(open(sys.argv[1]))['benchmarks'] if r.get('run_type') == 'iteration']
except Exception: b = []
print(1 if b and b[0]['converged'] and b[0]['real_time'] <= float(sys.argv[2]) else 0)" "$out/band-$s-$n.json" "$limit")"
    [[ "$ok" == 1 ]] || break
  done
done
table "${files[@]}"
echo
echo "JSON, load averages and /usr/bin/time -v output: $out"
