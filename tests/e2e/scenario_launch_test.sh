#!/usr/bin/env bash
# `afford scenario start|status|stop` on a two-component scenario: the listener starts after the
# talker's heartbeat; a talker killed with SIGKILL is reported (exit status, log tail) and restarted
# and the listener receives again; `stop` ends everything (launcher exit 0), leaves no process and
# no shared-memory file (a private /dev/shm, so parallel tests cannot hide or fake one).
set -euo pipefail
bin=$1
source "$(dirname "$0")/lib.sh"
require_mount_namespace
claim_domain
in_private_shm 4g "$bin" "$LOGDIR" <<'INNER'
set -euo pipefail
bin=$1 logs=$2
cat >"$logs/demo.yaml" <<YAML
scenario: launch-test
run_dir: $logs/runs
components:
  - name: listener
    executable: afford-example-listener
    after: [talker]
  - name: talker
    executable: afford-example-talker
    params: {rate_hz: 50}
    restart: on-failure
    backoff_s: [0.2, 2.0]
YAML
"$bin/afford" scenario start "$logs/demo.yaml" >"$logs/launcher.log" 2>&1 & launcher=$!
fail() { echo "FAIL: $*"; echo "--- launcher:"; cat "$logs/launcher.log"; kill -TERM $launcher 2>/dev/null; wait $launcher; exit 1; }
# Bounded polls on conditions that have no event to wait for (at most 30 s each).
until_ok() { local what=$1; shift; for _ in $(seq 60); do "$@" >/dev/null 2>&1 && return 0; sleep 0.5; done; fail "$what"; }
until_ok "both components up" "$bin/afford" scenario status "$logs/demo.yaml" --wait 5
grep -q "talker: started" "$logs/launcher.log" || fail "no start line"
# The order: the talker before the listener.
[ "$(grep -n 'talker: started' "$logs/launcher.log" | cut -d: -f1)" -lt \
  "$(grep -n 'listener: started' "$logs/launcher.log" | cut -d: -f1)" ] || fail "listener started before the talker"
"$bin/afford" scenario status "$logs/demo.yaml" --wait 5 | tee "$logs/status1.txt"
talker=$(grep 'talker: started' "$logs/launcher.log" | head -1 | sed 's/.*pid \([0-9]*\).*/\1/')
kill -KILL "$talker"
until_ok "the talker restarted" grep -q "talker: started (pid [0-9]*, start 2)" "$logs/launcher.log"
grep -q "talker: crashed: killed by signal 9" "$logs/launcher.log" || fail "the crash was not reported with its status"
grep -q "restart 1 of 5" "$logs/launcher.log" || fail "no restart count"
until_ok "the pipeline goes on after the restart" "$bin/afford" topic echo afford/examples/pose -n 2 --wait 5
until_ok "both components up again" "$bin/afford" scenario status "$logs/demo.yaml" --wait 5
pids=$(grep -o 'pid [0-9]*' "$logs/launcher.log" | cut -d' ' -f2 | sort -u)
"$bin/afford" scenario stop "$logs/demo.yaml" | tee "$logs/stop.txt"
rc=0; wait $launcher || rc=$?
[ $rc -eq 0 ] || fail "launcher exit $rc"
for p in $pids; do ! kill -0 "$p" 2>/dev/null || fail "process $p still runs"; done
left=$(ls /dev/shm)
[ -z "$left" ] || fail "left in /dev/shm: $left"
ls "$logs/runs/launch-test/"*/talker.log >/dev/null || fail "no per-component log"
grep -c "=== start" "$logs"/runs/launch-test/*/talker.log | grep -q 2 || fail "the talker's log lacks its two starts"
echo "--- launcher:"; cat "$logs/launcher.log"
grep -q "^(launcher) *localhost *alive *active" "$logs/status1.txt" || fail "status does not show the launcher alive"
# The machine (the heartbeat's host name) has its column, not the last error's.
grep -q "^component *host *liveness *state *pid *uptime_s *machine *last error$" "$logs/status1.txt" || fail "status columns"
grep -qE "^talker +localhost +alive +active +[0-9]+ +[0-9.]+ +$(hostname) *$" "$logs/status1.txt" || fail "the talker's row"
# A launcher killed with SIGKILL leaves its components running unsupervised: status says so.
"$bin/afford" scenario start "$logs/demo.yaml" >"$logs/launcher2.log" 2>&1 & launcher=$!
until_ok "both components up under a second launcher" "$bin/afford" scenario status "$logs/demo.yaml" --wait 5
kill -KILL $launcher; wait $launcher || true
orphans=$(grep -o 'pid [0-9]*' "$logs/launcher2.log" | cut -d' ' -f2 | sort -u)
# No launcher reaps them now: this script does, also when a check below fails.
trap 'for p in $orphans; do kill -KILL "$p" 2>/dev/null || true; done' EXIT
# (A tool started after the launcher's death never hears of it: absent; one that heard it: dead.)
rc=0; "$bin/afford" scenario status "$logs/demo.yaml" --wait 3 >"$logs/status2.txt" || rc=$?
grep -qE "^\(launcher\) *localhost *(absent|dead)" "$logs/status2.txt" || fail "status does not see the launcher gone"
cat "$logs/status2.txt"
[ $rc -ne 0 ] || fail "status exit 0 without a launcher"
grep -q "^talker .* alive" "$logs/status2.txt" || fail "the talker should still run"
grep -q "no supervision" "$logs/status2.txt" || fail "status does not say the components are unsupervised"
for p in $orphans; do kill -TERM "$p" 2>/dev/null || true; done
for p in $orphans; do timeout 10 tail --pid="$p" -f /dev/null || fail "process $p did not end"; done
# In the background: --detach returns once the launcher supervises; status and stop find it.
for p in $orphans; do ! kill -0 "$p" 2>/dev/null || fail "orphan $p still runs"; done
"$bin/afford" scenario start --detach "$logs/demo.yaml" >"$logs/detach.txt" 2>&1 || fail "detach: $(cat "$logs/detach.txt")"
cat "$logs/detach.txt"
grep -q "runs in the background on host 'localhost' (launcher pid [0-9]*)" "$logs/detach.txt" || fail "detach says nothing"
dpid=$(sed -n 's/.*launcher pid \([0-9]*\).*/\1/p' "$logs/detach.txt")
trap 'kill -TERM $dpid 2>/dev/null || true' EXIT
until_ok "both components up under the detached launcher" "$bin/afford" scenario status "$logs/demo.yaml" --wait 5
"$bin/afford" scenario stop "$logs/demo.yaml" >"$logs/stop2.txt" || fail "stop of the detached: $(cat "$logs/stop2.txt")"
timeout 30 tail --pid="$dpid" -f /dev/null || fail "the detached launcher did not end"
grep -q "talker: stopped" "$logs"/runs/launch-test/localhost-launcher.log || fail "the detached launcher's log"
echo "PASS: ordered start, crash reported and restarted, clean stop: no process, nothing in /dev/shm; a dead launcher shown; --detach"
INNER
