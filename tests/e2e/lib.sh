# Shared by the shell tests: a DDS domain of our own, background processes that are always reaped.
LOGDIR=$(mktemp -d /tmp/afford-e2e.XXXXXX)
declare -A PIDS=()

# Takes a free DDS domain id in 100..232 (the lock is held by this shell until it exits).
claim_domain() {
  for d in $(seq 100 232); do
    exec {fd}>"/tmp/afford-test-domain-$d.lock"
    if flock -n "$fd"; then export AFFORD_DOMAIN=$d; return 0; fi
    exec {fd}>&-
  done
  echo "no free DDS domain id" >&2; exit 1
}

start_bg() {  # start_bg NAME CMD...: runs CMD in the background, log in $LOGDIR/NAME.log
  local name=$1; shift
  "$@" >"$LOGDIR/$name.log" 2>&1 &
  PIDS[$name]=$!
}

stop_bg() {  # stop_bg NAME: SIGTERM, SIGKILL after 5 s; returns the exit code
  local name=$1 pid=${PIDS[$1]} rc=0
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" || rc=$?
  unset "PIDS[$name]"
  return $rc
}

cleanup() {
  for name in "${!PIDS[@]}"; do kill -KILL "${PIDS[$name]}" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$LOGDIR"
}
trap cleanup EXIT

# Skips the test (exit 0, saying why) where this shell may not make mount namespaces.
require_mount_namespace() {
  unshare --mount true 2>/dev/null || { echo "SKIPPED: cannot create a mount namespace here (needs root)"; exit 0; }
}

# in_private_shm SIZE ARGS... <<'SCRIPT': runs the bash script on stdin with ARGS in a mount namespace
# of its own over a fresh tmpfs /dev/shm of SIZE, so that files of tests running in parallel can
# neither hide nor fake a leftover. SIZE must hold every participant's segment (64 MiB each): a full
# tmpfs turns Fast DDS's page faults into SIGBUS.
in_private_shm() {
  local size=$1; shift
  unshare --mount --propagation private bash -c 'mount -t tmpfs -o size="$0" afford-shm /dev/shm && exec bash -s "$@"' \
    "$size" "$@"
}

# veth_link NS_A IF_A ADDR_A NS_B IF_B ADDR_B: joins two existing network namespaces by a veth pair
# (addresses in CIDR form), with IPv6 off and loopback up in both.
veth_link() {
  ip link add "$2" type veth peer name "$5"
  ip link set "$2" netns "$1"
  ip link set "$5" netns "$4"
  local n dev addr
  for n in "$1 $2 $3" "$4 $5 $6"; do
    read -r n dev addr <<<"$n"
    ip netns exec "$n" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
    ip netns exec "$n" ip link set lo up
    ip netns exec "$n" ip addr add "$addr" dev "$dev"
    ip netns exec "$n" ip link set "$dev" up
  done
}

# start_viewer: afford-viewer on a free port (log $LOGDIR/viewer.log); sets $port once it listens
# (its log says so), or fails the test. Bounded by 30 s times AFFORD_TEST_TIME_SCALE.
start_viewer() {
  start_bg viewer "$bin/afford-viewer" --set port=0
  port=""
  for _ in $(seq $((300 * ${AFFORD_TEST_TIME_SCALE:-1}))); do
    port=$(sed -n 's|.*serving http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$LOGDIR/viewer.log" | head -1)
    [ -n "$port" ] && return 0
    sleep 0.1
  done
  echo "FAIL: the viewer never said its port"; cat "$LOGDIR/viewer.log"; exit 1
}
