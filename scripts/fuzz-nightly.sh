#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 (AddressSanitizer + UndefinedBehaviorSanitizer) into
# build-fuzz/ and runs each for FUZZ_SECONDS (default 60) from its kept corpus
# (tests/fuzz/corpus/<target>). New inputs go to build-fuzz/corpus/<target>, findings (crash-*,
# leak-*, timeout-*, oom-*) to build-fuzz/findings/<target>. Exits 1 if any target found one; keep
# it as a regression test by copying it into tests/fuzz/corpus/<target>/ (docs/testing.md).
# FUZZ_TARGETS="urdf map" runs some of them.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang++-14 >/dev/null ||
  { echo "fuzz-nightly: needs clang-14 (apt-get install clang-14 libclang-rt-14-dev)"; exit 2; }
seconds=${FUZZ_SECONDS:-60}
targets=${FUZZ_TARGETS:-cloud_headers map urdf expression}
mkdir -p build-fuzz
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DAFFORD_FUZZ=ON -DAFFORD_BUILD_BENCH=OFF \
  -DAFFORD_BUILD_INTEROP=OFF >build-fuzz/build.log 2>&1 || { tail -20 build-fuzz/build.log; exit 2; }
# shellcheck disable=SC2046
cmake --build build-fuzz --parallel "$(nproc)" --target $(printf 'fuzz_%s ' $targets) \
  >>build-fuzz/build.log 2>&1 || { tail -40 build-fuzz/build.log; exit 2; }
found=0
for t in $targets; do
  work=build-fuzz/corpus/$t findings=build-fuzz/findings/$t
  mkdir -p "$work" "$findings"
  echo "== fuzz_$t: $seconds s"
  # -rss_limit_mb: an input that makes the loader take more is a finding (an unbounded read);
  # -timeout: one that takes longer than 10 s is a hang.
  if ! build-fuzz/bin/fuzz_"$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$work" "tests/fuzz/corpus/$t" \
      >"build-fuzz/fuzz_$t.log" 2>&1; then
    found=1
    echo "   FINDING: $(grep -m1 -E 'ERROR|SUMMARY|deadly|Timeout|out-of-memory' "build-fuzz/fuzz_$t.log")"
    ls "$findings"
  fi
  grep -E '^stat::number_of_executed_units|^stat::new_units_added' "build-fuzz/fuzz_$t.log" |
    sed 's/^/   /'
  grep -E '^#[0-9]+ +DONE' "build-fuzz/fuzz_$t.log" | sed 's/^/   /' || true
done
exit $found
