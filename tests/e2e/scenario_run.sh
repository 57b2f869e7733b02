# Sourced by the scripts that run a shipped scenario inside in_private_shm (lib.sh); they set bin,
# scenarios and logs first.

# start_scenario NAME [ARGS...]: `afford scenario start $scenarios/NAME.yaml` in the background
# (its pid in $launcher, its output in $logs/launcher.log, the run folders under $logs/runs).
start_scenario() {
  scenario_name=$1
  shift
  "$bin/afford" scenario start "$scenarios/$scenario_name.yaml" --run-dir "$logs/runs" "$@" \
    >"$logs/launcher.log" 2>&1 &
  launcher=$!
}

# fail MESSAGE: says why with the launcher's output and the tail of every component's log, stops
# the launcher, exits 1.
fail() {
  echo "FAIL: $*"; echo "--- launcher:"; cat "$logs/launcher.log"
  local f
  for f in "$logs"/runs/"$scenario_name"/*/*.log; do
    [ -e "$f" ] && { echo "--- $f:"; tail -15 "$f"; }
  done
  kill -TERM "$launcher" 2>/dev/null; wait "$launcher"
  exit 1
}

# stop_scenario: `afford scenario stop` ends the launcher within 30 s with exit 0, leaving nothing.
stop_scenario() {
  "$bin/afford" scenario stop "$scenarios/$scenario_name.yaml" --run-dir "$logs/runs" || fail "stop failed"
  local rc=0
  timeout $((30 * ${AFFORD_TEST_TIME_SCALE:-1})) tail --pid="$launcher" -f /dev/null || rc=$?
  [ $rc -eq 0 ] || fail "the launcher did not end within 30 s of stop"
  wait "$launcher" || fail "launcher exit $?"
  expect_nothing_left
}

# expect_nothing_left: no process the launcher started still runs, and /dev/shm is empty.
expect_nothing_left() {
  local p left
  for p in $(grep -o 'pid [0-9]*' "$logs/launcher.log" | cut -d' ' -f2 | sort -u); do
    ! kill -0 "$p" 2>/dev/null || fail "process $p still runs"
  done
  left=$(ls /dev/shm)
  [ -z "$left" ] || { date +%T.%N; ls -la --time-style=full-iso /dev/shm; fail "left in /dev/shm: $left"; }
}
