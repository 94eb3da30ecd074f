#!/usr/bin/env bash
# The main job, given a build directory:
#  1. the default verification study -- every operator, formula, field,
#     layout and refinement path of the built-in study (docs/method.md §3, §6),
#     the projection cases (§4) and short flow runs (§5) -- writing
#     results/results.csv and results/results.json, checked against theory
#     and the stored baselines;
#  2. the thesis case's velocity field before and after the projection;
#  3. the reports: reports/convergence.md (with figures) and
#     reports/dashboard.html (from the benchmark runs in reports/benchmarks/).
set -euo pipefail
build=${1:-build/release}
results=results
# No OMP_WAIT_POLICY of its own (ctest's presets set passive, for tests that
# share the cores): in one process, passive waiting made the default study
# take 81 s instead of 56-62 s on 2 cores, since cgnr's products on small
# matrices are parallel regions in quick succession, each then waking a
# sleeping thread. The ranks run one thread each, which never waits.
# The study's cases run on one MPI rank per core when the build has MPI (the
# PETSc build) and mpirun works: the groups of cases are dealt out as ranks
# ask for them, and rank 0 writes results byte-identical (cmp) to one process's
# (README, "Two commands"). One process of two threads keeps about 1.6 cores
# busy (user over real time; most of the study is its projection cases: SPQR
# on one BLAS thread, cgnr's small products), so two ranks of one thread each
# finish it sooner: the slowest rank 37 s against 56-62 s on 2 cores.
# SPHV_MAIN_RANKS=1 runs one process; SPHV_MAIN_RANKS=N asks for N ranks.
ranks=${SPHV_MAIN_RANKS:-$(nproc)}
if ! [[ "$ranks" =~ ^[1-9][0-9]*$ ]]; then
  echo "main job: SPHV_MAIN_RANKS must be a positive integer, not '$ranks'" >&2
  exit 2
fi
launch=("$build/verification/sphv")
if [ "$ranks" -gt 1 ] && ! grep -q '^SPHV_WITH_PETSC:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "main job: $build has no MPI (SPHV_WITH_PETSC=OFF); the study runs in one process"
elif [ "$ranks" -gt 1 ] && ! command -v mpirun > /dev/null; then
  echo "main job: no mpirun on PATH; the study runs in one process"
elif [ "$ranks" -gt 1 ]; then
  mpi=(mpirun -n "$ranks")
  if [ "$(id -u)" -eq 0 ]; then mpi+=(--allow-run-as-root); fi
  if [ "$ranks" -gt "$(nproc)" ]; then mpi+=(--oversubscribe); fi
  # Ranks that cannot start or talk here (no shared memory, a container
  # without a process manager) are found by the quick study on them (a few
  # seconds), not after the default one.
  probe=$(mktemp -d)
  trap 'rm -rf "$probe"' EXIT
  if timeout 120 env OMP_NUM_THREADS=1 "${mpi[@]}" "$build/verification/sphv" verify --study quick \
    --quiet --no-tables --out "$probe" > /dev/null 2>&1; then
    launch=(env OMP_NUM_THREADS=1 "${mpi[@]}" "$build/verification/sphv")
    echo "main job: the default study on $ranks MPI ranks (SPHV_MAIN_RANKS=1 for one process)"
  else
    echo "main job: the quick study failed on $ranks MPI ranks here; the study runs in one process" >&2
  fi
  rm -rf "$probe"
fi
status=0
"${launch[@]}" verify --out "$results" --no-tables --check || status=$?
if [ "$status" -ne 0 ] && [ "$status" -ne 4 ]; then exit "$status"; fi
echo "main job: wrote $results/results.csv and $results/results.json"
/usr/bin/python3 reports/thesis_case_field.py --sphv "$build/verification/sphv" \
  --solver spqr --out "$results/thesis-case-velocity.csv"
/usr/bin/python3 reports/generate.py --results "$results" --benchmarks reports/benchmarks --out reports
echo "main job: reports are reports/convergence.md and reports/dashboard.html"
# A failed theory or baseline check (status 4) is reported after the reports
# are written, so a person can read what failed.
if [ "$status" -eq 4 ]; then echo "main job: verify --check FAILED (see above)" >&2; fi
exit "$status"
