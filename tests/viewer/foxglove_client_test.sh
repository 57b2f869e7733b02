#!/usr/bin/env bash
# ctest viewer_foxglove_test (issue 19): afford-viewer as an independent Foxglove client sees it.
# A Primitives message with every member set (the one topic_pub_test round-trips) is published
# with `afford topic pub`; Foxglove's own client library in Node.js subscribes to the viewer's
# channel and decodes the CDR from the advertised omgidl schema alone: every field must equal what
# was published. The viewer's index page lists the channel. Then a client that subscribes to the
# camera's 640x480 clouds and reads nothing: another client still gets clouds, the stalled one's
# oldest frames are dropped, and the viewer's memory stays bounded.
#   foxglove_client_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
source "$src/tests/e2e/lib.sh"
claim_domain
export AFFORD_VIEWER_WEB=$src/components/viewer/web
if [ ! -d "$AFFORD_VIEWER_WEB/node_modules/@foxglove/ws-protocol" ]; then
  echo "SKIP: components/viewer/web has no node_modules (scripts/install-deps.sh runs npm ci)"
  exit 77
fi
scale=${AFFORD_TEST_TIME_SCALE:-1}
topic=test/viewer/primitives
sent=$(sed -n '/^const char\* const kPrimitives = R"(/,/^})";/p' "$src/tests/support/sample_messages.hpp" |
  sed '1s/.*R"(//; $s/)";$//')

start_viewer  # sets $port
start_bg pub "$bin/afford" topic pub "$topic" afford::msg::Primitives "$sent" --rate 2 --count 0

timeout $((120 * scale)) node "$src/tests/viewer/foxglove_client.mjs" "ws://127.0.0.1:$port" "$topic" \
  $((90 * scale)) > "$LOGDIR/client.out" 2> "$LOGDIR/client.err" || {
  echo "FAIL: the client got no message"; cat "$LOGDIR/client.err" "$LOGDIR/viewer.log"; exit 1; }

python3 - "$LOGDIR/client.out" "$sent" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
got, channel = json.loads(lines[0]), json.loads(lines[1])
sent = json.loads(sys.argv[2])
ok = True
if got != sent:
    ok = False
    print("FAIL: decoded != published\nsent:", json.dumps(sent, indent=1), "\ngot:", json.dumps(got, indent=1))
for k, v in {"encoding": "cdr", "schemaEncoding": "omgidl", "schemaName": "afford::msg::Primitives"}.items():
    if channel.get(k) != v:
        ok = False
        print(f"FAIL: channel {k} = {channel.get(k)!r}, expected {v!r}")
print("decoded every field as published" if ok else "", channel)
sys.exit(0 if ok else 1)
PY
# The same primitives in Foxglove's 3D schema, for its 3D panel: a derived channel in JSON.
timeout $((120 * scale)) node "$src/tests/viewer/foxglove_client.mjs" "ws://127.0.0.1:$port" "$topic/scene" \
  $((90 * scale)) > "$LOGDIR/scene.out" 2> "$LOGDIR/scene.err" || {
  echo "FAIL: no scene on $topic/scene"; cat "$LOGDIR/scene.err"; exit 1; }
python3 - "$LOGDIR/scene.out" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
scene, channel = json.loads(lines[0]), json.loads(lines[1])
assert channel["schemaName"] == "foxglove.SceneUpdate" and channel["encoding"] == "json", channel
ids = [e["id"] for e in scene["entities"]]
assert ids == ["primitive-3", "primitive-7"], ids
plane, rail = scene["entities"]
assert plane["frame_id"] == "camera_optical" and len(plane["lines"][0]["points"]) == 3, plane
assert rail["cylinders"][0]["size"] == {"x": 0.04, "y": 0.04, "z": 1.1}, rail
print("the scene channel: a plane outline and the rail's cylinder, in camera_optical")
PY
# ... and as foxglove::FrameTransforms (OMG IDL, CDR) for Foxglove's frame tree: world -> stance
# -> the cloud's frame, as published.
timeout $((120 * scale)) node "$src/tests/viewer/foxglove_client.mjs" "ws://127.0.0.1:$port" "$topic/tf" \
  $((90 * scale)) > "$LOGDIR/tf.out" 2> "$LOGDIR/tf.err" || {
  echo "FAIL: no transforms on $topic/tf"; cat "$LOGDIR/tf.err"; exit 1; }
python3 - "$LOGDIR/tf.out" "$sent" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
tf, channel, sent = json.loads(lines[0]), json.loads(lines[1]), json.loads(sys.argv[2])
assert channel["schemaName"] == "foxglove::FrameTransforms" and channel["encoding"] == "cdr", channel
ws, sc = tf["transforms"]
assert (ws["parent_frame_id"], ws["child_frame_id"]) == ("world", "stance"), ws
assert (sc["parent_frame_id"], sc["child_frame_id"]) == ("stance", "camera_optical"), sc
for got, pose in ((ws, sent["X_WS"]), (sc, sent["X_SC"])):
    assert got["translation"] == pose["position"] and got["rotation"] == pose["orientation"], (got, pose)
assert ws["timestamp"] == {"sec": 1766300000, "nsec": 123456789}, ws
print("the tf channel: world -> stance -> camera_optical as published")
PY
curl -sf "http://127.0.0.1:$port/channels" | grep -q "$topic" || { echo "FAIL: /channels does not list $topic"; exit 1; }
echo "/channels lists $topic"
stop_bg pub || true

# A stalled client: the clouds (3.7 MB each at 10 Hz) would pile up without the bounded queue.
stall_s=$((20 * scale))
start_bg camera "$bin/afford-sim-camera" --set scene="$src/components/sim/scenes/staircase.yaml" \
  --set camera=front_2m --set rate_hz=10 --set imu_rate_hz=0
start_bg stalled python3 "$src/tests/viewer/stalled_client.py" 127.0.0.1 "$port" afford/camera/points "$stall_s"
sleep_until() { for _ in $(seq $((600 * scale))); do eval "$1" && return 0; sleep 0.1; done; return 1; }
sleep_until '[ -s "$LOGDIR/stalled.log" ]' || { echo "FAIL: the stalled client never subscribed"; cat "$LOGDIR/stalled.log"; exit 1; }
timeout $((120 * scale)) node "$src/tests/viewer/foxglove_client.mjs" "ws://127.0.0.1:$port" afford/camera/points \
  $((90 * scale)) > "$LOGDIR/cloud.out" 2> "$LOGDIR/cloud.err" || {
  echo "FAIL: beside a stalled client, another got no cloud"; cat "$LOGDIR/cloud.err"; exit 1; }
python3 -c "import json,sys; m=json.loads(open(sys.argv[1]).readline()); assert m['width']==640 and len(m['points'])==3*640*480, m.keys()" "$LOGDIR/cloud.out"
echo "beside a stalled client, another decoded a 640x480 cloud"
# The cloud as foxglove::PointCloud (CDR) for Foxglove's 3D panel: its finite points, 16 bytes each.
timeout $((120 * scale)) node "$src/tests/viewer/foxglove_client.mjs" "ws://127.0.0.1:$port" \
  afford/camera/points/pointcloud $((90 * scale)) > "$LOGDIR/pc.out" 2> "$LOGDIR/pc.err" || {
  echo "FAIL: no foxglove PointCloud"; cat "$LOGDIR/pc.err"; exit 1; }
python3 - "$LOGDIR/pc.out" <<'PY'
import json, struct, sys
lines = open(sys.argv[1]).read().splitlines()
pc, channel = json.loads(lines[0]), json.loads(lines[1])
assert channel["schemaName"] == "foxglove::PointCloud" and channel["encoding"] == "cdr", channel
assert pc["point_stride"] == 16 and [f["name"] for f in pc["fields"]][:3] == ["x", "y", "z"], pc["fields"]
assert all(f["type"] == "FLOAT32" for f in pc["fields"][:3]), pc["fields"]
n = len(pc["data"]) // 16
assert len(pc["data"]) % 16 == 0 and 0.5 * 640 * 480 < n <= 640 * 480, len(pc["data"])
x, y, z = struct.unpack("<3f", bytes(pc["data"][:12]))
assert 0.1 < z < 20 and abs(x) < 20 and abs(y) < 20, (x, y, z)
print(f"the pointcloud channel: {n} finite points in {pc['frame_id']}, the first at z {z:.2f} m")
PY
wait "${PIDS[stalled]}" || true
peak_kb=$(awk '/VmHWM/ {print $2}' "/proc/${PIDS[viewer]}/status")
stop_bg camera || true
stop_bg viewer
grep "messages sent" "$LOGDIR/viewer.log" || true
grep -q "client 1: [1-9][0-9]* messages sent" "$LOGDIR/viewer.log" || {
  echo "FAIL: the viewer did not count what it sent"; cat "$LOGDIR/viewer.log"; exit 1; }
# The stalled client drops nearly every cloud of its 20 s (the others at most the few that came
# while they read their one message).
dropped=$(sed -n 's/.*client [0-9]*: [0-9]* messages sent, \([0-9]*\) dropped.*/\1/p' "$LOGDIR/viewer.log" | sort -n | tail -1)
[ "${dropped:-0}" -ge 10 ] || { echo "FAIL: the stalled client's clouds were not dropped"; exit 1; }
# The bound: the viewer's own code and DDS (~100 MB) and at most client_queue_frames clouds per
# client; unbounded, 20 s of clouds are ~740 MB. Under AddressSanitizer (scripts/sanitize.sh sets
# ASAN_OPTIONS) freed memory waits in its quarantine first: 256 MB more (its quarantine_size_mb).
bound_mb=400
[ -z "${ASAN_OPTIONS:-}" ] || bound_mb=$((bound_mb + 256))
echo "peak memory ${peak_kb} kB, ${dropped} clouds dropped for the stalled client (bound ${bound_mb} MB)"
[ "$peak_kb" -lt $((bound_mb * 1024)) ] || { echo "FAIL: the viewer's memory grew to ${peak_kb} kB"; exit 1; }
echo PASS
