#!/usr/bin/env bash
# ctest install_package_test: afford as a robot PC gets it, without the source tree.
# - `cmake --install` into a prefix, and a user's CMake project (tests/install/consumer) built with
#   find_package(afford) against it: FK of the bundled robot from the installed data, and a typed
#   sample over DDS;
# - the Debian packages (CPack): afford and afford-dev, extracted into a throwaway root; `afford
#   --help` and the table scenario (Fig. 6) run from the installed paths; the consumer builds against
#   the extracted afford-dev too.
# Everything after the install runs in a mount namespace where the source tree and the build
# folder are hidden (empty tmpfs over them), so nothing can come from there.
#   install_package_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$(realpath "$1") build=$(realpath "$2")
source "$src/tests/e2e/lib.sh"
require_mount_namespace
claim_domain
work=$LOGDIR
cp -r "$src/tests/install/consumer" "$src/tests/e2e/scenario_run.sh" "$work/"
fail() { echo "FAIL: $*"; exit 1; }

echo "== cmake --install --strip"
cmake --install "$build" --prefix "$work/prefix" --strip > "$work/install.log" 2>&1 ||
  { tail -20 "$work/install.log"; fail "cmake --install"; }
echo "== cpack -G DEB"
(cd "$build" && cpack -G DEB -B "$work/debs" > "$work/cpack.log" 2>&1) || { tail -20 "$work/cpack.log"; fail "cpack"; }
mkdir -p "$work/root"
for deb in "$work"/debs/afford_*.deb "$work"/debs/afford-dev_*.deb; do
  [ -f "$deb" ] || fail "no $(basename "$deb") from cpack: $(ls "$work/debs")"
  dpkg-deb -x "$deb" "$work/root"
done
dpkg-deb -f "$work"/debs/afford_*.deb Depends | grep -q libfastrtps || fail "afford's Depends lack Fast DDS"
dpkg-deb -f "$work"/debs/afford-dev_*.deb Depends | grep -q "afford (= " || fail "afford-dev does not depend on afford"

hide=("$src")
case $build/ in "$src"/*) ;; *) hide+=("$build") ;; esac
in_private_shm 2g "$work" "${hide[@]}" <<'INNER'
set -euo pipefail
work=$1
shift
for dir in "$@"; do mount -t tmpfs -o size=1m afford-hidden "$dir"; done
cd "$work"   # the old working directory may be one of the hidden ones
bin=$work/root/usr/bin scenarios=$work/root/usr/share/afford/scenarios logs=$work
source "$work/scenario_run.sh"
consumer() {  # consumer PREFIX NAME: configure, build and run the user's project against PREFIX
  cmake -S "$work/consumer" -B "$work/$2" -DCMAKE_PREFIX_PATH="$1" > "$work/$2.log" 2>&1 &&
    cmake --build "$work/$2" >> "$work/$2.log" 2>&1 || { tail -30 "$work/$2.log"; fail "consumer against $1"; }
  "$work/$2/consumer" || fail "the consumer built against $1 failed"
}
echo "== the consumer against cmake --install's prefix"
consumer "$work/prefix" consumer-prefix
echo "== the consumer against the extracted afford-dev"
consumer "$work/root/usr" consumer-deb
echo "== afford --help from the package"
"$bin/afford" --help | grep -q "scenario" || fail "afford --help"
echo "== the table scenario from the installed paths"
export XDG_CACHE_HOME=$work/cache
start_scenario table
# From an empty cache the scenario first makes both maps of the right hand (seconds here, 205 s
# each under ASan): the wait for hypotheses starts once affordances, which waits for them, has.
scale=${AFFORD_TEST_TIME_SCALE:-1}
for _ in $(seq $((6000 * scale))); do
  grep -q "^affordances: started" "$logs/launcher.log" 2>/dev/null && break
  kill -0 "$launcher" 2>/dev/null || break
  sleep 0.1  # a log line has no event to wait on
done
grep -q "^affordances: started" "$logs/launcher.log" || fail "the map tasks did not end within $((600 * scale)) s"
"$bin/afford" topic echo afford/affordances/hypotheses -n 1 --json --full --wait $((120 * scale)) > "$work/hypotheses.json" ||
  fail "no hypotheses within 120 s of the affordances' start"
python3 - "$work/hypotheses.json" <<'PY' || fail "wrong hypotheses"
import json, sys
h = json.loads(open(sys.argv[1]).readline())
print("%d hypotheses, %d reachable" % (len(h["hypotheses"]), h["reachable_count"]))
assert h["reachable_count"] > 0
PY
grep -q "of map_right_hand: $bin/afford .*--robot $work/root/usr/share/afford/" "$work"/runs/table/*/map_right_hand.log ||
  fail "the scenario did not run from the installed paths"
stop_scenario
echo "1 passed, 0 failed"
INNER
