#!/usr/bin/env bash
# The README's test command: installs what is missing, configures, builds
# (Release, -j2) and runs the quick ctest suite (everything not labelled slow).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --workflow --preset release
