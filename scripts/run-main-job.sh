#!/usr/bin/env bash
# The main job, given a build directory: for now `sphv eval` on a built-in
# example (the default verification study replaces it, issue 3).
set -euo pipefail
build=${1:-build/release}
mkdir -p results
"$build/verification/sphv" eval --example --out results/example_eval.csv
echo "main job: wrote results/example_eval.csv"
