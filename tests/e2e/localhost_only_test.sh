#!/usr/bin/env bash
# With the default transport no DDS packet leaves the host. Components run in a network namespace
# whose only non-loopback interface is one end of a veth pair; its transmit counter must not move.
# The positive control opts in to that interface (AFFORD_INTERFACES) and must see packets, so the
# test can fail.
set -euo pipefail
bin=$1
ns=afford-lo-$$
if ! ip netns add "$ns" 2>/dev/null; then
  echo "SKIPPED: cannot create a network namespace here (needs root and iproute2)"; exit 0
fi
source "$(dirname "$0")/lib.sh"
trap 'ip netns del "$ns" 2>/dev/null || true; ip netns del "$ns-peer" 2>/dev/null || true; cleanup' EXIT
ip netns add "$ns-peer"
veth_link "$ns" "veth-$$" 10.213.0.1/24 "$ns-peer" "vpeer-$$" 10.213.0.2/24
# Multicast needs a route in a namespace without a default route.
ip netns exec "$ns" ip route add 224.0.0.0/4 dev "veth-$$"
export AFFORD_DOMAIN=7  # the namespace is private: no other test shares its network

tx() { ip netns exec "$ns" cat "/sys/class/net/veth-$$/statistics/tx_packets"; }

run_pair() {  # run_pair EXTRA_ENV...: talker + listener + CLI echo inside the namespace
  ip netns exec "$ns" env "$@" timeout 20 "$bin/afford-example-listener" --name lo-listener >"$LOGDIR/l.log" 2>&1 &
  local l=$!
  ip netns exec "$ns" env "$@" timeout 20 "$bin/afford-example-talker" --name lo-talker --set rate_hz=100 >"$LOGDIR/t.log" 2>&1 &
  local t=$!
  ip netns exec "$ns" env "$@" timeout 20 "$bin/afford" topic echo afford/examples/pose -n 20 --wait 15 >"$LOGDIR/echo.log"
  kill -TERM $t $l; wait $t $l || true
  [ "$(grep -c 'frame_id: world' "$LOGDIR/echo.log")" -eq 20 ] || { echo "FAIL: echo got no samples"; cat "$LOGDIR"/*.log; exit 1; }
}

before=$(tx); run_pair AFFORD_TRANSPORT=shm,udp; after=$(tx)
echo "default transport: $((after - before)) packets out of the veth"
[ "$after" -eq "$before" ] || { echo "FAIL: DDS traffic left the host"; exit 1; }

before=$(tx); run_pair AFFORD_TRANSPORT=udp; after=$(tx)
echo "UDP only, loopback: $((after - before)) packets out of the veth"
[ "$after" -eq "$before" ] || { echo "FAIL: DDS traffic left the host"; exit 1; }

before=$(tx); run_pair AFFORD_TRANSPORT=udp AFFORD_INTERFACES=10.213.0.1; after=$(tx)
echo "opted in to 10.213.0.1 (control): $((after - before)) packets out of the veth"
[ "$after" -gt "$before" ] || { echo "FAIL: the control sent nothing: the test cannot see leaks"; exit 1; }
echo "1 passed, 0 failed"
