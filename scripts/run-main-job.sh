#!/usr/bin/env bash
# The main job, given a build directory: the default verification study
# (issue 3) -- every operator, formula, field, layout and refinement path of
# the built-in study -- writing results/results.csv and results/results.json.
set -euo pipefail
build=${1:-build/release}
# The study alternates parallel operator loops with serial bookkeeping;
# passive waiting keeps idle OpenMP workers from spinning on shared cores.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
"$build/verification/sphv" verify --out results --no-tables
echo "main job: wrote results/results.csv and results/results.json"
