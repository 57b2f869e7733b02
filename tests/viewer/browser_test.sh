#!/usr/bin/env bash
# ctest viewer_browser_test (issue 19): afford-viewer's page in headless Chromium while the
# staircase scene's perception runs (the robot before the first step as in scenarios/
# staircase.yaml, its head camera at 10 Hz, afford-perception and afford-affordances; the map tasks
# of the full scenario are left out: they take minutes and staircase_test covers them). The
# checks are tests/viewer/browser_test.mjs's; the hypotheses' (affordance, end effector) pairs it
# expects are read from DDS by `afford topic echo`, not from the viewer.
#   browser_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
source "$src/tests/e2e/lib.sh"
export AFFORD_VIEWER_WEB=$src/components/viewer/web
for need in node_modules/puppeteer-core dist/index.html; do
  [ -e "$AFFORD_VIEWER_WEB/$need" ] || {
    echo "SKIP: components/viewer/web/$need is missing (scripts/install-deps.sh: npm ci, npm run build)"; exit 77; }
done
command -v "${AFFORD_CHROMIUM:-chromium}" >/dev/null 2>&1 || {
  echo "SKIP: no chromium (scripts/install-deps.sh installs Debian's)"; exit 77; }
claim_domain
scale=${AFFORD_TEST_TIME_SCALE:-1}
scene=$src/components/sim/scenes/staircase.yaml

start_bg robot "$bin/afford-sim-robot" --set "stance=[0.65, -0.25, 0]" --set "posture=[neck_pitch=0.8]"
start_bg camera "$bin/afford-sim-camera" --set scene="$scene" --set mount=head_camera --set rate_hz=10
start_bg perception "$bin/afford-perception"
start_bg affordances "$bin/afford-affordances"
start_viewer  # sets $port

pairs=$(timeout $((120 * scale)) "$bin/afford" topic echo afford/affordances/hypotheses --count 1 --json \
  --wait $((90 * scale)) | python3 -c '
import json, sys
m = json.loads(sys.stdin.readline())
print(json.dumps(sorted({h["affordance"] + "/" + h["end_effector"] for h in m["hypotheses"]})))') || {
  echo "FAIL: no hypotheses on DDS"; tail -5 "$LOGDIR"/*.log; exit 1; }
echo "afford-affordances publishes: $pairs"

rc=0
timeout $((300 * scale)) node "$src/tests/viewer/browser_test.mjs" "http://127.0.0.1:$port/" "$pairs" \
  $((180 * scale)) || rc=$?
[ $rc -eq 0 ] || { echo "FAIL (exit $rc); the viewer's log:"; tail -20 "$LOGDIR/viewer.log"; exit 1; }
echo PASS
