#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the
# main job (the default verification study, writing its results and reports).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
exec bash scripts/run-main-job.sh build/release
