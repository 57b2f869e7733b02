#!/usr/bin/env bash
# A /dev/shm too small for Fast DDS's segments (a container's; Docker's default is 64 MiB) must not
# crash components with SIGBUS: they warn, name the problem and talk over UDP on 127.0.0.1 (a
# camera's 4.6 MB clouds still arrive). A /dev/shm full of what dead processes left is cleaned,
# and shared memory used. Shared memory as the only transport in too small a /dev/shm is a clear
# error, not a crash. Two participants starting at once do not both count the same room (one takes
# shared memory, the other UDP). Each case in a private /dev/shm of its size.
set -euo pipefail
bin=$1 scenes=$2
source "$(dirname "$0")/lib.sh"
require_mount_namespace
claim_domain

echo "--- 16 MiB /dev/shm: UDP, the clouds arrive"
in_private_shm 16m "$bin" "$scenes" "$LOGDIR" <<'INNER'
set -euo pipefail
bin=$1 scenes=$2 logs=$3
"$bin/afford-sim-camera" --set scene="$scenes/table.yaml" --set camera=front_1m --set rate_hz=5 \
  >"$logs/camera.log" 2>&1 & cam=$!
rc=0; timeout 60 "$bin/afford" topic echo afford/camera/points -n 3 --wait 30 >"$logs/echo.log" 2>&1 || rc=$?
kill -TERM $cam; rcam=0; wait $cam || rcam=$?
echo "echo exit $rc, camera exit $rcam (SIGTERM)"
[ $rc -eq 0 ] && [ $rcam -eq 0 ] || { echo "FAIL"; cat "$logs/camera.log" "$logs/echo.log" | tail -20; exit 1; }
grep -q "seq:" "$logs/echo.log" || { echo "FAIL: no cloud printed"; exit 1; }
grep "/dev/shm has 16.0 MiB free, .* needs 65.0 MiB .*shared memory off" "$logs/camera.log" ||
  { echo "FAIL: the camera did not say why it left shared memory"; cat "$logs/camera.log"; exit 1; }
INNER

echo "--- 100 MiB /dev/shm full of a dead process's segment: cleaned, shared memory used"
in_private_shm 100m "$bin" "$LOGDIR" <<'INNER'
set -euo pipefail
bin=$1 logs=$2
dead=fastrtps_00dead00beef0000
head -c $((60 << 20)) /dev/zero >/dev/shm/$dead   # written in full, as Fast DDS writes its own
touch /dev/shm/${dead}_el
touch -d '-1 minute' /dev/shm/$dead /dev/shm/${dead}_el
"$bin/afford-example-talker" --set rate_hz=50 >"$logs/talker.log" 2>&1 & t=$!
# The reader after the talker has its segment (then it finds no room and takes UDP); a bounded poll.
for _ in $(seq 100); do grep -q "active on DDS" "$logs/talker.log" && break; sleep 0.1; done
rc=0; timeout 30 "$bin/afford" topic echo afford/examples/pose -n 2 --wait 20 >/dev/null || rc=$?
segments=$(ls /dev/shm | grep -cE '^fastrtps_[0-9a-z]{16}$' || true)
kill -TERM $t; wait $t || { echo "FAIL: talker exit $?"; cat "$logs/talker.log"; exit 1; }
[ $rc -eq 0 ] || { echo "FAIL: no samples"; cat "$logs/talker.log"; exit 1; }
[ ! -e /dev/shm/$dead ] || { echo "FAIL: the dead segment is still there"; exit 1; }
grep "removed 2 files that dead processes left" "$logs/talker.log" || { echo "FAIL: no word of the cleaning"; cat "$logs/talker.log"; exit 1; }
! grep -q "shared memory off" "$logs/talker.log" || { echo "FAIL: the talker left shared memory"; exit 1; }
echo "segments of living participants while running: $segments"
[ "$segments" -ge 1 ] || { echo "FAIL: no shared-memory segment in use"; exit 1; }
INNER

echo "--- shared memory alone in a 16 MiB /dev/shm: an error naming the problem"
in_private_shm 16m "$bin" "$LOGDIR" <<'INNER'
set -euo pipefail
bin=$1 logs=$2
rc=0; AFFORD_TRANSPORT=shm timeout 30 "$bin/afford-example-talker" >"$logs/shm-only.log" 2>&1 || rc=$?
echo "talker exit $rc"
cat "$logs/shm-only.log"
[ $rc -ne 0 ] && [ $rc -lt 128 ] && [ $rc -ne 124 ] || { echo "FAIL: expected an error exit, not a signal or a hang"; exit 1; }
grep -q "cannot use shared memory: /dev/shm has .* MiB free" "$logs/shm-only.log" || { echo "FAIL: the error does not name the problem"; exit 1; }
INNER
echo "--- two participants starting at once in a 100 MiB /dev/shm: one takes shared memory, one UDP"
in_private_shm 100m "$bin" "$LOGDIR" <<'INNER'
set -euo pipefail
bin=$1 logs=$2
"$bin/afford-example-talker" --set rate_hz=50 >"$logs/t2.log" 2>&1 & t=$!
rc=0; timeout 30 "$bin/afford" topic echo afford/examples/pose -n 2 --wait 20 >/dev/null 2>"$logs/e2.log" || rc=$?
kill -TERM $t; rt=0; wait $t || rt=$?
echo "echo exit $rc, talker exit $rt"
[ $rc -eq 0 ] && [ $rt -eq 0 ] || { echo "FAIL: a crash (135: SIGBUS)"; cat "$logs/t2.log" "$logs/e2.log"; exit 1; }
n=$(cat "$logs/t2.log" "$logs/e2.log" | grep -c "shared memory off" || true)
[ "$n" -eq 1 ] || { echo "FAIL: $n participants left shared memory, expected 1"; cat "$logs/t2.log" "$logs/e2.log"; exit 1; }
INNER
echo "PASS: no SIGBUS; UDP when /dev/shm is small; leftovers cleaned; shm-only refused clearly"
