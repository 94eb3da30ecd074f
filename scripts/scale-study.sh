#!/usr/bin/env bash
# The scale study (docs/method.md §8.5; README, "The scale study"): the
# projection of N fluid particles on [0,1]^d (jitter 0.1, h = 2 dx, Wendland
# C2, Brookshaw rows, mirrored boundary) with every solver, N from 10^4 to
# 10^6 in 2D and 3D. A solver is tried at a size only if it converged within
# LIMIT seconds at the size before, so each one runs up to the largest N it
# reaches. Every run records its times, iterations, peak memory and backward
# error.
#
# q against a direct solution: each size's runs keep their q, and once all
# have run every converged q is compared with the reference run's, the first
# of cholmod, spqr and petsc-mumps to converge at that size
# (scale-study-compare.py; the measure of sphv project's direct_check). The
# reference is solved once per size, not once per run: at 3D 97 336 sphv
# project's own direct check (cholmod) took 597 s, which inside a run's
# LIMIT left no time for the solver under test.
#
# A solver is skipped at N, and not run, when its wall time at the size
# before, scaled linearly to N, already exceeds LIMIT: no solver's time
# grows more slowly than N (each reads the particles and the matrix, and no
# iteration count falls with N), so such a run could only time out.
#
# ctest runs it as `scale.study` (label slow: hours, most of them spent in
# the solvers that time out at 10^5 and 10^6) and at toy sizes as
# `scale.study_smoke` (quick).
#
# Usage:  scripts/scale-study.sh [BUILD_DIR]      (default build/release)
# Env:    SIZES_2D, SIZES_3D (target N, default "10000 100000 1000000"; each
#         becomes the nearest whole lattice, e.g. 316^2 = 99 856; "none" for
#         none), SOLVERS (default every registered one, `sphv list solvers`),
#         LIMIT (seconds per run, default 600), MEMORY_LIMIT (GiB of
#         address space per run, default two thirds of MemTotal: a direct
#         factorisation at 10^6 can ask for more than the machine has, and
#         is then recorded as out of memory instead of swapping the machine
#         to a halt; "none" for no limit, which is also what a binary that
#         cannot start under one gets, with a warning: a sanitizer build),
#         OUT (default BUILD_DIR/scale-study), OMP_NUM_THREADS (default 1)
# Writes: OUT/scale.json (format: docs/formats.md, "Scale study") and
#         OUT/scale.md, each written to a temporary file and renamed; the
#         per-run reports and logs under OUT/runs/.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${1:-$here/../build/release}"
sphv="$build/verification/sphv"
die() { echo "scale-study.sh: $*" >&2; exit 1; }
[[ -x "$sphv" ]] || die "$sphv not found (cmake --build $build)"
[[ -x /usr/bin/time ]] || die "/usr/bin/time not found (Debian package 'time'; scripts/install-deps.sh installs it)"
sizes2="${SIZES_2D:-10000 100000 1000000}"
sizes3="${SIZES_3D:-10000 100000 1000000}"
[[ "$sizes2" == none ]] && sizes2=""
[[ "$sizes3" == none ]] && sizes3=""
limit="${LIMIT:-600}"
[[ "$limit" =~ ^[1-9][0-9]*$ ]] || die "LIMIT must be a positive whole number of seconds, got '$limit'"
memory_gib="${MEMORY_LIMIT:-$(awk '/^MemTotal:/ {print int($2 * 2 / 3 / 1048576)}' /proc/meminfo)}"
[[ "$memory_gib" =~ ^[1-9][0-9]*$ || "$memory_gib" == none ]] ||
  die "MEMORY_LIMIT must be a positive whole number of GiB or 'none', got '$memory_gib'"
# A sanitizer build reserves terabytes of address space for its shadow memory
# and cannot start under any ulimit -v: then run without the limit, and say so.
if [[ "$memory_gib" != none ]] && "$sphv" --version > /dev/null 2>&1 &&
   ! bash -c 'ulimit -v "$1" && "$2" --version; exit $?' _ $((memory_gib * 1048576)) "$sphv" > /dev/null 2>&1; then
  echo "scale-study.sh: warning: $sphv does not start under a $memory_gib GiB address-space limit" \
       "(a sanitizer build?); the runs have no memory limit" >&2
  memory_gib=none
fi
# limited CMD...: CMD under the memory limit, in a subshell (the limit is the run's alone).
limited() {
  if [[ "$memory_gib" == none ]]; then "$@"; else ( ulimit -v $((memory_gib * 1048576)); exec "$@" ); fi
}
solvers="${SOLVERS:-$("$sphv" list solvers | awk '{print $1}')}"
known="$("$sphv" list solvers | awk '{print $1}')"
for s in $solvers; do
  grep -qx -- "$s" <<< "$known" || die "unknown solver '$s' (sphv list solvers)"
done
out="${OUT:-$build/scale-study}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
mkdir -p "$out/runs"
rm -f "$out"/runs/*

# cells N D: the lattice side whose d-th power is nearest N.
cells() { /usr/bin/python3 -c "import sys; n, d = int(sys.argv[1]), int(sys.argv[2]); print(max(2, round(n ** (1.0 / d))))" "$1" "$2"; }

# wall RUN_STEM: the run's wall-clock seconds from its GNU time report.
wall() {
  /usr/bin/python3 -c "import sys; sys.path.insert(0, sys.argv[1]); from gnu_time import wall_seconds
print(wall_seconds(open(sys.argv[2]).read()))" "$here" "$1.time"
}

study() {  # study D SIZES
  local d="$1" sizes="$2" alive="$solvers" n c dx h box velocity tag s rc prev_n=""
  local -A prev_wall=()
  if [[ "$d" == 2 ]]; then box="0,0,1,1"; velocity="sin(3*x)*y;cos(2*y)+x*x"
  else box="0,0,0,1,1,1"; velocity="sin(3*x)*y*z;cos(2*y)+x*x;x*y-z*z"; fi
  for n in $sizes; do
    [[ "$n" =~ ^[1-9][0-9]*$ ]] || die "sizes must be positive integers, got '$n'"
    c="$(cells "$n" "$d")"
    n=$((c ** d))
    tag="${d}d-$n"
    # The linear-growth rule (file comment): skip before making the layout.
    local run_now=""
    for s in $alive; do
      if [[ -n "$prev_n" ]]; then
        local predicted
        predicted="$(/usr/bin/python3 -c "print(f'{${prev_wall[$s]} * $n / $prev_n:.0f}')")"
        if (( predicted > limit )); then
          echo "$d $n $s" > "$out/runs/$tag-$s.case"
          echo "$(printf '%.2f' "${prev_wall[$s]}") s at N = $prev_n, x $n/$prev_n = $predicted s > the $limit s limit" \
            > "$out/runs/$tag-$s.skipped"
          echo "scale-study.sh: ${d}D, $n fluid particles, $s skipped (predicted $predicted s)" >&2
          continue
        fi
      fi
      run_now="$run_now $s"
    done
    [[ -n "$run_now" ]] || break
    dx="$(/usr/bin/python3 -c "print(repr(1.0 / $c))")"
    h="$(/usr/bin/python3 -c "print(repr(2.0 / $c))")"
    "$sphv" layout --dx "$dx" --jitter 0.1 --band "$h" --box "$box" --kernel wendland-c2 --h "$h" \
      --out "$out/runs/P-$tag.csv" > /dev/null || die "sphv layout failed for ${d}D N ~ $n"
    local next=""
    for s in $run_now; do
      echo "scale-study.sh: ${d}D, $n fluid particles, $s (limit $limit s, memory $memory_gib GiB)" >&2
      rc=0
      limited timeout --kill-after=30 "$limit" \
        /usr/bin/time -v -o "$out/runs/$tag-$s.time" "$sphv" project \
        --particles "$out/runs/P-$tag.csv" --kernel wendland-c2 --h "$h" --laplacian brookshaw \
        --velocity "$velocity" --boundary mirror --box "$box" --solver "$s" --direct-check off \
        --out "$out/runs/R-$tag-$s.csv" --report "$out/runs/$tag-$s.json" \
        > "$out/runs/$tag-$s.log" 2>&1 || rc=$?
      echo "$rc" > "$out/runs/$tag-$s.rc"
      echo "$d $n $s" > "$out/runs/$tag-$s.case"
      if [[ "$rc" == 0 ]]; then
        next="$next $s"
        prev_wall[$s]="$(wall "$out/runs/$tag-$s")"
      fi
    done
    local ref=""
    for s in cholmod spqr petsc-mumps; do
      if [[ " $next " == *" $s "* ]]; then ref="$s"; break; fi
    done
    local pairs=()
    for s in $next; do
      [[ "$s" == "$ref" ]] || pairs+=("$out/runs/R-$tag-$s.csv" "$out/runs/$tag-$s.qdiff")
    done
    if [[ -n "$ref" && ${#pairs[@]} -gt 0 ]]; then
      /usr/bin/python3 "$here/scale-study-compare.py" "$out/runs/P-$tag.csv" "$ref" \
        "$out/runs/R-$tag-$ref.csv" "${pairs[@]}" || die "comparing q with $ref's failed (${d}D N = $n)"
    fi
    rm -f "$out/runs/P-$tag.csv" "$out/runs/R-$tag-"*.csv
    alive="$next"
    prev_n="$n"
    [[ -n "$alive" ]] || break
  done
}

study 2 "$sizes2"
study 3 "$sizes3"
/usr/bin/python3 "$here/scale-study-report.py" "$out" "$limit" "$memory_gib"
