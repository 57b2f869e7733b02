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
