#!/usr/bin/env bash
# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer (docs/testing.md
# "Sanitizers"): builds build-asan/ with -DAFFORD_SANITIZE=address,undefined, runs ctest with every
# report written to build-asan/sanitizer-reports/ (a report also fails its test: exit code 86), and
# ends with the number of reports. Extra arguments go to ctest (-L unit, -R name). Export
# AFFORD_TEST_DATA (scripts/fetch-test-data.sh) to include the real-data tests. Every test's timeout
# and bounded waits are stretched by AFFORD_TEST_TIME_SCALE (4 in this build).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DAFFORD_SANITIZE=address,undefined >/dev/null
cmake --build build-asan --parallel "$(nproc)"
reports=$PWD/build-asan/sanitizer-reports
rm -rf "$reports" && mkdir -p "$reports"
# new_delete_type_mismatch=0: Fast DDS 2.9 itself deletes RTPSWriter/RTPSReader members through a
# type of the wrong size (all frames in libfastrtps, at every writer's and reader's deletion).
export ASAN_OPTIONS=log_path=$reports/asan:exitcode=86:new_delete_type_mismatch=0
export UBSAN_OPTIONS=log_path=$reports/ubsan:print_stacktrace=1:exitcode=86
rc=0
(cd build-asan && ctest --parallel 2 --timeout 1500 "$@") || rc=$?
n=$(find "$reports" -type f | wc -l)
echo "sanitizer reports: $n (in $reports)"
[ "$n" -eq 0 ] || rc=1
exit $rc
