#!/usr/bin/env bash
# Issue 20, round trip: the camera's clouds of the staircase, recorded while afford-perception and
# afford-affordances ran on them live, replayed by `afford play` into a fresh perception and
# affordances: every frame both runs processed gives the same primitives and the
# same hypotheses as the live run did for that frame (matched by the cloud's stamp; processing
# times aside). Perception takes gravity as a parameter (the camera's view is fixed) so that
# nothing but the cloud decides its output.
#   replay_perception_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
source "$src/tests/e2e/lib.sh"
claim_domain
fail() { echo "FAIL: $*"; for f in "$LOGDIR"/*.log; do echo "== $f"; tail -20 "$f"; done; exit 1; }
web=$src/components/viewer/web
[ -d "$web/node_modules/@mcap/core" ] || { echo "SKIP: no $web/node_modules (install-deps.sh: npm ci)"; exit 77; }
scale=${AFFORD_TEST_TIME_SCALE:-1}
scene=$src/components/sim/scenes/staircase.yaml
# staircase front_2m: gravity in the camera's optical frame (afford sim render prints it).
gravity=$("$bin/afford" sim render "$scene" --camera front_2m -o "$LOGDIR/view.pcd" | sed 's/.*frame: //')
pipeline() {  # pipeline SUFFIX: perception and affordances, gravity fixed, no robot state
  start_bg "perception$1" "$bin/afford-perception" --set "gravity=[$gravity]" --set 'state_topic=""'
  start_bg "affordances$1" "$bin/afford-affordances"
}
# The number of messages on a topic a recording holds so far (its complete chunks).
# A recording under way has no index yet: bag info scans it (and exits 78, saying so).
count() {
  local info
  info=$("$bin/afford" bag info --json "$1" 2>/dev/null || true)
  python3 -c "import json,sys; j=json.loads(sys.argv[1]); print(sum(c['messages'] for c in j['channels'] if c['topic']=='$2'))" "$info" 2>/dev/null || echo 0
}
# Until a small recording (no clouds in it: a scan is cheap) holds N messages on TOPIC, at most
# 30 s; what it holds.
wait_count() {  # wait_count FILE TOPIC N
  local n=0 end=$((SECONDS + 30 * scale))
  while [ $SECONDS -lt $end ]; do n=$(count "$1" "$2"); [ "$n" -ge "$3" ] && break; sleep 0.2; done
  echo "$n"
}
topics=(afford/camera/points afford/perception/primitives afford/affordances/hypotheses)

# Live: the recorder first, so that it has every cloud the components had.
start_bg rec_live "$bin/afford" record "${topics[@]}" -o "$LOGDIR/live.mcap"
pipeline _live
start_bg camera "$bin/afford-sim-camera" --set "scene=$scene" --set camera=front_2m --set rate_hz=2 \
  --set imu_rate_hz=0
timeout $((120 * scale)) "$bin/afford" topic echo afford/affordances/hypotheses -n 5 --wait 60 \
  > /dev/null || fail "no 5 hypotheses from the live pipeline"
echo "$(date +%T) live: 5 hypotheses"
stop_bg camera || true
stop_bg perception_live || true
stop_bg affordances_live || true
stop_bg rec_live || fail "the live recorder failed"

# Replay: fresh components; only the clouds come from the file.
start_bg rec_replay "$bin/afford" record "${topics[@]:1}" -o "$LOGDIR/replay.mcap"
pipeline _replay
# Connected before the first cloud: the replay's recorder reads both outputs (bounded poll).
end=$((SECONDS + 60 * scale))
while [ $SECONDS -lt $end ] && [ "$(grep -c "afford record: recording" "$LOGDIR/rec_replay.log")" -lt 2 ]; do
  sleep 0.1
done
"$bin/afford" play "$LOGDIR/live.mcap" --topics afford/camera/points --wait $((60 * scale)) \
  > "$LOGDIR/play.log" 2>&1 || fail "afford play"
echo "$(date +%T) replayed"
live_frames=$(count "$LOGDIR/live.mcap" afford/affordances/hypotheses)
clouds=$(count "$LOGDIR/live.mcap" afford/camera/points)
# Every replayed frame through both components (fewer only if they dropped one: 60 s at most).
wait_count "$LOGDIR/replay.mcap" afford/affordances/hypotheses "$live_frames" > /dev/null
stop_bg perception_replay || true
stop_bg affordances_replay || true
stop_bg rec_replay || fail "the replay recorder failed"

export AFFORD_VIEWER_WEB=$web
for run in live replay; do
  for t in primitives:afford/perception/primitives hypotheses:afford/affordances/hypotheses; do
    node "$src/tests/recorder/mcap_export.mjs" "$LOGDIR/$run.mcap" "${t#*:}" > "$LOGDIR/$run.${t%%:*}.jsonl" ||
      fail "export $run ${t#*:}"
  done
done
echo "$(date +%T) comparing"
python3 - "$LOGDIR" "$clouds" <<'PY' || fail "the replay differs from the live run"
import json, sys
d, clouds = sys.argv[1], int(sys.argv[2])
def by_stamp(path):
    out = {}
    for line in open(path):
        m = json.loads(line)
        m.pop("processing_ms", None)
        out[(m["header"]["stamp"]["sec"], m["header"]["stamp"]["nanosec"])] = m
    return out
for kind in ("primitives", "hypotheses"):
    live, replay = by_stamp(f"{d}/live.{kind}.jsonl"), by_stamp(f"{d}/replay.{kind}.jsonl")
    common = sorted(set(live) & set(replay))
    print(f"{kind}: {len(live)} live, {len(replay)} replayed, {len(common)} frames in both ({clouds} clouds)")
    # The live components stop right after the camera (a cloud or two in flight is recorded but
    # not processed), and a replayed first frame may come before a component matched: the frames
    # both runs processed are compared.
    assert len(common) >= 3, "too few frames to compare"
    for s in common:
        assert live[s] == replay[s], f"{kind} of the frame stamped {s} differ"
PY
echo "PASS: replayed clouds give the live primitives and hypotheses"
