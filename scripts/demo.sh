#!/usr/bin/env bash
# Installs what is missing, builds, and runs the staircase demo (scenarios/staircase.yaml, Fig. 8-11
# of the paper): the simulated robot's head scan -> perception -> affordances with the right hand's
# and foot's reachability maps (made once, cached) -> afford-memory; the handrail's hold verified by
# touch; whole-body IK for Fig. 10's configurations on the verified hold, every component a process,
# started and stopped by the scenario launcher as a user would (`afford scenario start`).
# Everything stays on this machine (loopback + shared memory).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/phases.sh
phase "install" bash scripts/install-deps.sh
phase "build" bash scripts/build.sh
bin=build/bin
export AFFORD_DOMAIN=${AFFORD_DOMAIN:-42}
run_dir=$(mktemp -d /tmp/afford-demo.XXXXXX)
echo "== afford scenario start scenarios/staircase.yaml (DDS domain $AFFORD_DOMAIN, logs under $run_dir)"
phase "demo" "$bin/afford" scenario start scenarios/staircase.yaml --run-dir "$run_dir"
result=$(ls "$run_dir"/staircase/*/planner-result.json)
echo "== the result file: $result"
python3 - "$result" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
reach = [h for h in r["hypotheses"] if h["reachable"]]
print("%d hypotheses, %d reachable" % (len(r["hypotheses"]), len(reach)))
for h in reach:
    if h.get("verification") in ("verified", "rejected"):
        print("  h%d %s %s: %s by touch" % (h["id"], h["affordance"], h["end_effector"],
                                           h["verification"]))
for g in r["goals"]:
    print("  %-16s %-10s hypotheses %s, stability index %.2f, %d joints" % (
        g["name"], g["status"], g.get("hypotheses"), g.get("stability_index", 0), len(g.get("q", []))))
    for t in g.get("targets", []):
        if "tcp_to_axis_m" in t:
            print("    h%d: the TCP %.4f m from the rail's axis (the palm on its surface)" % (
                t["hypothesis"], t["tcp_to_axis_m"]))
    if "scene_clearance_m" in g:
        print("    smallest clearance to the scene: %.3f m (%s)" % (
            g["scene_clearance_m"], g["scene_clearance_between"]))
PY
phases_report
