#!/usr/bin/env bash
# ctest swing_door_vm_test: makes the coarse right-hand stability map the affordances need on the
# host (native speed, ~4 s, cached in the build folder where scenarios/swing-door.yaml's task finds
# it: the emulated CPUs would take minutes), then runs swing_door_test inside the vcan VM.
#   swing_door_vm_test.sh SOURCE_DIR BUILD_DIR ROBOT_YAML
set -euo pipefail
src=$1 build=$2 robot=$3
cache=$build/test-data/cache   # XDG_CACHE_HOME: the scenario's ${cache_dir} is $cache/afford
map=$cache/afford/armar4_like-right_hand-coarse.afrm
if [ ! -f "$map" ]; then
  mkdir -p "$(dirname "$map")"
  "$build/bin/afford" reachability generate --robot "$robot" --eef right_hand --coarse -j 2 -q -o "$map.part"
  mv "$map.part" "$map"
fi
# The test inside waits for its results by progress (at most 1500 s) and 60 s for the launcher, then
# fails with the components' logs: the VM's own limit comes after that (and before ctest's 1700 s).
export VCAN_VM_TIMEOUT=1620
exec bash "$(dirname "$0")/../hal/run_in_vcan_vm.sh" "$src" "$build" \
  env XDG_CACHE_HOME="$cache" "$build/bin/swing_door_test" --gtest_brief=1
