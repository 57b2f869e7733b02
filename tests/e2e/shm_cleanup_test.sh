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
INNER
echo "1 passed, 0 failed"
