#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (labels: unit, integration, e2e).
# Extra arguments go to ctest (e.g. -L unit).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 300 "$@"
