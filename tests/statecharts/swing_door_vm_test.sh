#!/usr/bin/env bash
# ctest swing_door_vm_test: the loop scenarios over CAN (the swing-door experiment, the staircase's
# handrail) on two robot PCs, for a kernel without AF_CAN.
# The CAN PC is the vcan VM (a real kernel with vcan0) running the board and its driver; this host,
# the robot PC, runs everything else. They are joined by a tap device inside a network namespace
# the test makes (10.231.78.1 here, .2 in the guest), so DDS goes over a real link and nothing can
# leave the namespace. Makes the coarse right-hand stability map first (~4 s, cached in the build
# folder where the scenarios' tasks find it; the staircase's tasks make its other maps there).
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
# The guest image needs apt-get's network, which the namespace has not: made (or found) out here,
# in the user's cache (not the build folder's XDG_CACHE_HOME the test sets for the map).
export VCAN_VM_CACHE=${VCAN_VM_CACHE:-${XDG_CACHE_HOME:-${HOME:-/root}/.cache}/afford/vcan-vm}
rc=0
bash "$src/tools/vcan-vm/run-in-vcan-vm.sh" --prepare || rc=$?
[ "$rc" -eq 0 ] || exit "$rc"   # 77: no VM can be had here, said in one line

ns=afford-door-$$ tap=afford-tap
if ! ip netns add "$ns" 2>/dev/null; then
  echo "SKIPPED: cannot create a network namespace here (needs root and iproute2)"; exit 77
fi
trap 'ip netns del "$ns" 2>/dev/null || :' EXIT
ip -n "$ns" link set lo up
ip -n "$ns" tuntap add dev "$tap" mode tap
ip -n "$ns" addr add 10.231.78.1/24 dev "$tap"
ip -n "$ns" link set "$tap" up
ip netns exec "$ns" env XDG_CACHE_HOME="$cache" AFFORD_SWING_DOOR_VM="$tap 10.231.78.1 10.231.78.2/24" \
  "$build/bin/swing_door_test" --gtest_brief=1
