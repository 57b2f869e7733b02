#!/usr/bin/env bash
# The staircase demo (scenarios/staircase.yaml) from a clean start, under the launcher: the loop of
# Fig. 11 (a head scan into afford-memory, the handrail's hold verified by touch, the result in the
# belief), then Fig. 10's configurations on the verified hold in the result file (the right hand's
# hold on the handrail solved; with the right foot on the first tread solved; the palm on the rail's
# surface where it was pressed and no link in the perceived scene); perception killed mid-run
# (SIGKILL) is reported, restarted, and the pipeline goes on to the result; the run's recording
# (the record block) is whole and holds the verification's topics; the end leaves no
# process and nothing in /dev/shm (a private one, so that parallel tests cannot hide or fake a file).
#   staircase_scenario_test.sh BIN_DIR SCENARIOS_DIR CACHE_DIR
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
export XDG_CACHE_HOME=$cache                    # the maps are made once per build folder
start_scenario staircase
# Killed mid-run, not at its start: once it works (its log says it is active on DDS); bounded polls.
for _ in $(seq 100); do grep -q "perception: started" "$logs/launcher.log" && break; sleep 0.1; done
for _ in $(seq 100); do grep -qs "active on DDS" "$logs"/runs/staircase/*/perception.log && break; sleep 0.1; done
pid=$(grep "perception: started" "$logs/launcher.log" | head -1 | sed 's/.*pid \([0-9]*\).*/\1/')
kill -KILL "$pid"
end_s=$((300 * ${AFFORD_TEST_TIME_SCALE:-1}))  # stretched under sanitizers, as every test's time
rc=0; timeout "$end_s" tail --pid=$launcher -f /dev/null || rc=$?
[ $rc -eq 0 ] || { kill -TERM $launcher; fail "the scenario did not end within $end_s s"; }
wait $launcher || fail "launcher exit $?"
grep -q "perception: crashed: killed by signal 9" "$logs/launcher.log" || fail "the crash was not reported"
grep -q "perception: started (pid [0-9]*, start 2)" "$logs/launcher.log" || fail "perception was not restarted"
run=$(dirname "$(ls "$logs"/runs/staircase/*/planner-result.json)") || fail "no result file"
grep -q "head scan done" "$run/scan.log" || fail "no head scan"
cat "$run/belief.log"
python3 - "$run/planner-result.json" "$run/verify.log" <<'PY' || fail "wrong results"
import json, re, sys
r = json.load(open(sys.argv[1]))
hs = {h["id"]: h for h in r["hypotheses"]}
reach = [h for h in hs.values() if h["reachable"]]
print("%d hypotheses, %d reachable" % (len(hs), len(reach)))
holds = [h for h in reach if h["affordance"] == "hold" and h["end_effector"] == "right_hand"]
assert holds, "a reachable hold of the right hand (the handrail)"
# The right handrail (y = -0.45 in W: -0.2 in the stance frame), seen over the head scan.
assert any(abs(h["centre_S_m"][1] + 0.2) < 0.05 for h in holds), holds
# Verified by touch: afford-verify's result (20 N at most 10 mm of give), and the memory's state.
m = re.search(r"hypothesis (\d+) \(hold right_hand\): verified \(resists\), peak ([\d.]+) N, "
              r"displacement ([\d.]+) mm", open(sys.argv[2]).read())
assert m, "no verified hold in verify.log"
hid, peak, give = int(m.group(1)), float(m.group(2)), float(m.group(3))
print("hold h%d verified: %.1f N, %.1f mm" % (hid, peak, give))
assert peak >= 20 and give <= 10
assert hs[hid]["verification"] == "verified", hs[hid]
goals = {g["name"]: g for g in r["goals"]}
for name in ("grasp", "grasp_and_step"):
    g = goals[name]
    print("%s: %s, stability index %.2f" % (name, g["status"], g["stability_index"]))
    assert g["status"] == "solved", name
    assert len(g["q"]) == len(g["joint_names"]) == 31
    assert hs[g["hypotheses"][0]]["verification"] == "verified", "on the verified hold"
step = hs[goals["grasp_and_step"]["hypotheses"][1]]
assert step["affordance"] == "support" and step["end_effector"] == "right_foot"
assert abs(step["centre_S_m"][2] - 0.17) < 0.03, "the first tread (0.17 m)"
# Issue 17: the scene went to the IK; the palm on the rail (r = 0.02 m); no link in the scene.
assert r["obstacles"] > 3, r["obstacles"]
for name in ("grasp", "grasp_and_step"):
    g = goals[name]
    hold = g["targets"][0]
    print("%s: TCP %.4f m from the rail's axis, clearance %.3f m (%s)" % (
        name, hold["tcp_to_axis_m"], g["scene_clearance_m"], g["scene_clearance_between"]))
    assert 0.012 < hold["tcp_to_axis_m"] < 0.03, hold
    assert g["scene_clearance_m"] >= -0.005, g["scene_clearance_m"]
PY
# Issue 20: the scenario's record block left a whole recording beside the logs.
info=$("$bin/afford" bag info --json "$run/recording.mcap") || fail "no whole recording: $info"
python3 - "$info" <<'PY' || fail "the recording lacks its topics"
import json, sys
j = json.loads(sys.argv[1])
counts = {c["topic"]: c["messages"] for c in j["channels"]}
print("recording.mcap:", counts)
assert j["indexed"], "no index: the recorder was not stopped cleanly"
for t in ("afford/robot/state", "afford/statechart/transitions", "afford/verification/result"):
    assert counts.get(t, 0) > 0, t
PY
expect_nothing_left
cat "$logs/launcher.log"
echo "PASS: staircase results, perception restarted, its recording, nothing left behind"
INNER
