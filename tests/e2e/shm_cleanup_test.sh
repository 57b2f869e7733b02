#!/usr/bin/env bash
# Components stopped by SIGINT/SIGTERM delete every DDS entity: no shared-memory file is left.
# They run in a mount namespace of their own with a private /dev/shm, so files of other tests
# running in parallel cannot hide or fake a leftover.
set -euo pipefail
bin=$1
source "$(dirname "$0")/lib.sh"
require_mount_namespace
claim_domain
in_private_shm 512m "$bin" "$LOGDIR" <<'INNER'
set -euo pipefail
bin=$1 logs=$2
"$bin/afford-example-listener" --name shm-listener >"$logs/l.log" 2>&1 & l=$!
"$bin/afford-example-talker" --name shm-talker --set rate_hz=200 >"$logs/t.log" 2>&1 & t=$!
# The talker's samples reach the listener over shared memory: wait until it has received some.
timeout 30 "$bin/afford" topic echo afford/examples/pose -n 3 --wait 20 >/dev/null
during=$(ls /dev/shm | wc -l)
echo "shared-memory files while running: $during"
[ "$during" -gt 0 ] || { echo "FAIL: no shared-memory files at all: is SHM used?"; exit 1; }
kill -INT $t; kill -TERM $l
rt=0; rl=0; wait $t || rt=$?; wait $l || rl=$?
echo "exit codes: talker $rt (SIGINT), listener $rl (SIGTERM)"
[ $rt -eq 0 ] && [ $rl -eq 0 ] || { echo "FAIL: non-zero exit"; cat "$logs"/*.log; exit 1; }
left=$(ls /dev/shm)
if [ -n "$left" ]; then echo "FAIL: left in /dev/shm:"; echo "$left"; exit 1; fi
echo "nothing left in /dev/shm"
# A talker killed with SIGKILL leaves its files: afford doctor reports them (exit 0: a warning),
# --clean removes them. Their times are set back past the 2 s a starting process is given.
"$bin/afford-example-talker" --name shm-victim --set rate_hz=200 >"$logs/v.log" 2>&1 & v=$!
timeout 30 "$bin/afford" topic echo afford/examples/pose -n 1 --wait 20 >/dev/null
kill -KILL $v; wait $v || true
[ -n "$(ls /dev/shm)" ] || { echo "FAIL: SIGKILL left nothing to find"; exit 1; }
touch -d '1 minute ago' /dev/shm/*
"$bin/afford" doctor >"$logs/doctor.txt" || { echo "FAIL: doctor failed"; cat "$logs/doctor.txt"; exit 1; }
cat "$logs/doctor.txt"
grep -q '^warn  /dev/shm: [0-9]* files of dead processes' "$logs/doctor.txt" ||
  { echo "FAIL: doctor did not report the leftovers"; exit 1; }
"$bin/afford" doctor --clean | grep '/dev/shm: removed'
left=$(ls /dev/shm)
if [ -n "$left" ]; then echo "FAIL: left after doctor --clean:"; echo "$left"; exit 1; fi
echo "doctor --clean left nothing"
INNER
echo "1 passed, 0 failed"
