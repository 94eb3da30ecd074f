#!/usr/bin/env bash
# The projection at scale from the command line (docs/method.md §8; README,
# "At scale"): N fluid particles on [0,1]^2 (jitter 0.1, h = 2 dx, Wendland
# C2), Brookshaw rows, mirrored boundary, one PETSc AMG solver, on R MPI
# ranks. Writes the layout, the fields and the solver's report to OUT and
# prints one line per run: wall time, peak resident memory (the largest
# rank's, from /usr/bin/time -v), iterations and the report's times.
#
# Not in ctest: at N = 10^7 it needs minutes and ~15 GB.
#
# Usage:  scripts/scale-2d.sh [BUILD_DIR]          (default build/release)
# Env:    CELLS (cells per side, default 3163: N = 10 004 569), RANKS
#         (default "1"; "1 2" also compares q between 1 and 2 ranks. Each
#         rank assembles only its own rows, but every rank holds all the
#         particles and the whole neighbour list: at 10^6 the largest of 2
#         ranks peaked at 0.85 GiB against 1.21 GiB for one),
#         SOLVER (default petsc-gmres-gamg), OUT (default a
#         temporary directory), KEEP=1 to keep the particle and result files,
#         OMP_NUM_THREADS (threads per rank for the neighbour search and the
#         assembly; default 1)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="${1:-$root/build/release}"
sphv="$build/verification/sphv"
cells="${CELLS:-3163}"
ranks="${RANKS:-1}"
solver="${SOLVER:-petsc-gmres-gamg}"
out="${OUT:-$(mktemp -d)}"
die() { echo "scale-2d.sh: $*" >&2; exit 1; }
[[ -x "$sphv" ]] || die "$sphv not found (cmake --build $build)"
[[ "$cells" =~ ^[1-9][0-9]*$ ]] || die "CELLS must be a positive integer, got '$cells'"
mkdir -p "$out"

dx="$(/usr/bin/python3 -c "print(repr(1.0 / $cells))")"
h="$(/usr/bin/python3 -c "print(repr(2.0 / $cells))")"
velocity="$(printf 'sin(3*x)*y\073cos(2*y)+x*x')"
mpi=(mpirun)
if [[ "$(id -u)" == 0 ]]; then mpi+=(--allow-run-as-root); fi
mpi+=(--bind-to none)

echo "scale-2d.sh: $cells x $cells fluid particles, h = 2 dx, $solver, files in $out"
start=$SECONDS
"$sphv" layout --dx "$dx" --jitter 0.1 --band "$h" --kernel wendland-c2 --h "$h" --out "$out/P.csv"
echo "scale-2d.sh: layout written in $((SECONDS - start)) s"

for r in $ranks; do
  [[ "$r" =~ ^[1-9][0-9]*$ ]] || die "RANKS must be positive integers, got '$r'"
  OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" /usr/bin/time -v -o "$out/time-$r.txt" "${mpi[@]}" -n "$r" "$sphv" project \
    --particles "$out/P.csv" --kernel wendland-c2 --h "$h" --laplacian brookshaw \
    --velocity "$velocity" --boundary mirror --box 0,0,1,1 --solver "$solver" \
    --out "$out/R-$r.csv" --report "$out/S-$r.json" > "$out/log-$r.txt" 2>&1 ||
    die "$r rank(s): sphv project failed (exit $?); see $out/log-$r.txt"
  /usr/bin/python3 - "$out" "$r" "$here" <<'EOF'
import json, sys
out, r = sys.argv[1], sys.argv[2]
sys.path.insert(0, sys.argv[3])
from gnu_time import peak_rss_kib, wall_seconds
rep = json.load(open(f"{out}/S-{r}.json"))
t = open(f"{out}/time-{r}.txt").read()
wall, rss = wall_seconds(t), peak_rss_kib(t) / 2**20
print(f"ranks {r}: wall {wall:.2f} s, peak RSS {rss:.2f} GiB (largest process), "
      f"{rep['solver']} converged={rep['converged']} iterations={rep['iterations']} "
      f"backward error {rep['measured']:.2e}, assembly {rep['assembly_seconds']:.1f} s, "
      f"setup {rep['setup_seconds']:.1f} s, solve {rep['solve_seconds']:.1f} s")
EOF
done
set -- $ranks
if [[ $# -ge 2 ]]; then
  /usr/bin/python3 "$root/verification/tests/scripts/compare_columns.py" "$out/R-$1.csv" "$out/R-$2.csv" q 1e-8
fi
if [[ "${KEEP:-0}" != 1 ]]; then rm -f "$out"/P.csv "$out"/R-*.csv; fi
echo "scale-2d.sh: done in $((SECONDS - start)) s"
