#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (labels: unit, integration, e2e; socketcan:
# inside the vcan VM). Extra arguments go to ctest (e.g. -L unit). docs/testing.md tells more.
# The real third-party test data is read from AFFORD_TEST_DATA (else from the cache that
# scripts/fetch-test-data.sh fills, where it is complete); without it those tests skip.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/phases.sh
phase "install" bash scripts/install-deps.sh
phase "build" bash scripts/build.sh
if [ -z "${AFFORD_TEST_DATA:-}" ]; then
  cache=${XDG_CACHE_HOME:-$HOME/.cache}/afford/test-data
  if bash scripts/fetch-test-data.sh --verify "$cache" >/dev/null 2>&1; then export AFFORD_TEST_DATA=$cache; fi
fi
echo "== test data: ${AFFORD_TEST_DATA:-none (AFFORD_TEST_DATA is not set: the tests that need it skip)}"
rc=0
phase "tests" bash -c 'set -o pipefail; cd build && ctest --output-on-failure --parallel "$(nproc)" --timeout 300 "$@" | tee ctest-output.log' ctest "$@" || rc=$?
phases_report
bash scripts/test-summary.sh build
exit "$rc"
