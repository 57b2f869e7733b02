#!/usr/bin/env bash
# The table demo (scenarios/table.yaml, Fig. 6) from a clean start, under the launcher: the
# hypotheses on afford/affordances/hypotheses, read with `afford topic echo` as a user would, hold
# support, lean and grasp; the right hand (the one map of the scenario) reaches the table top's
# support (0.76 m) and grasps of the objects on it; `afford scenario stop` ends it, leaving no
# process and nothing in /dev/shm (a private one).
#   table_scenario_test.sh BIN_DIR SCENARIOS_DIR CACHE_DIR
set -euo pipefail
bin=$1 scenarios=$2 cache=$3
source "$(dirname "$0")/lib.sh"
require_mount_namespace
claim_domain
mkdir -p "$cache"
in_private_shm 4g "$bin" "$scenarios" "$cache" "$LOGDIR" "$(dirname "$0")" <<'INNER'
set -euo pipefail
bin=$1 scenarios=$2 cache=$3 logs=$4
source "$5/scenario_run.sh"
export XDG_CACHE_HOME=$cache                    # the map is made once per build folder
start_scenario table
# The first hypotheses come after the map (~4 s when not cached) and one camera frame (1 Hz).
"$bin/afford" topic echo afford/affordances/hypotheses -n 1 --json --full --wait $((120 * ${AFFORD_TEST_TIME_SCALE:-1})) >"$logs/hypotheses.json" ||
  fail "no hypotheses within $((120 * ${AFFORD_TEST_TIME_SCALE:-1})) s"
python3 - "$logs/hypotheses.json" <<'PY' || fail "wrong hypotheses"
import json, sys
hyps = json.loads(open(sys.argv[1]).readline())
hs = hyps["hypotheses"]
print("%d hypotheses, %d reachable" % (len(hs), hyps["reachable_count"]))
for h in hs:
    print("  %-8s %-11s primitive %3d reachable %-5s stability %.2f" % (
        h["affordance"], h["end_effector"], h["primitive_id"], h["reachable"], h["best_stability"]))
kinds = {h["affordance"] for h in hs}
for k in ("support", "lean", "grasp"):
    assert k in kinds, "no %s hypothesis" % k
# The poses of the best end-effector placements are in the stance frame (z up from the floor).
sup = [h["best_poses"][0]["position"]["z"] for h in hs
       if h["affordance"] == "support" and h["reachable"] and h["best_poses"]]
print("reachable support heights:", ["%.2f" % z for z in sup])
assert any(abs(z - 0.76) < 0.05 for z in sup), "the table top (0.76 m) is a reachable support"
grasps = [h for h in hs if h["affordance"] == "grasp" and h["reachable"]]
assert len(grasps) >= 3, "the right hand reaches at least the can, the mug and the bottle on the table"
assert all(h["end_effector"] == "right_hand" for h in hs if h["reachable"]), "only the right hand has a map"
assert hyps["reachable_count"] == sum(h["reachable"] for h in hs)
PY
stop_scenario
cat "$logs/launcher.log"
echo "PASS: table hypotheses over DDS, clean stop"
INNER
