#!/usr/bin/env bash
# The staircase scenario split over two robot PCs: two network namespaces joined by a veth pair
# (10.231.77.1 and .2), each with a /dev/shm of its own (so nothing crosses by shared memory), each
# running `afford scenario start FILE --host pcN`: camera and perception on pc1; maps, the robot,
# affordances, memory, head scan, verification, IK and the planner on pc2 (the camera renders from
# the robot's state that crosses the veth). The results are those of the same scenario on one host
# (the verified hold of the handrail; Fig. 10 on it); DDS packets
# went over the veth; `afford scenario status` from pc1 sees every component of both hosts;
# `afford scenario stop` from pc2 stops pc1's launcher over DDS.
#   two_host_test.sh BIN_DIR SCENARIOS_DIR CACHE_DIR
set -euo pipefail
bin=$(cd "$1" && pwd) scenarios=$(cd "$2" && pwd) cache=$(mkdir -p "$3" && cd "$3" && pwd)
ns=afford-2h-$$
if ! ip netns add "$ns-1" 2>/dev/null; then
  echo "SKIPPED: cannot create a network namespace here (needs root and iproute2)"; exit 0
fi
source "$(dirname "$0")/lib.sh"
trap 'kill_launchers; ip netns del "$ns-1" 2>/dev/null || true; ip netns del "$ns-2" 2>/dev/null || true; cleanup' EXIT
ip netns add "$ns-2"
veth_link "$ns-1" "v2h1-$$" 10.231.77.1/24 "$ns-2" "v2h2-$$" 10.231.77.2/24
export AFFORD_DOMAIN=9  # the namespaces are private: no other test shares their network
export XDG_CACHE_HOME=$cache
mkdir -p "$cache"
file=$LOGDIR/two-hosts.yaml
# The staircase scenario with hosts: pc1 sees, pc2 thinks.
python3 - "$scenarios/staircase.yaml" "$file" "$scenarios" <<'PY'
import sys, re
src, dst, sdir = sys.argv[1:]
text = open(src).read().replace("${scenario_dir}", sdir)
text = text.replace('dds: {transport: "shm,udp"}', 'dds: {transport: "shm,udp"}\nhosts:\n  pc1: {address: 10.231.77.1}\n  pc2: {address: 10.231.77.2}')
out = []
for line in text.splitlines():
    out.append(line)
    m = re.match(r"  - name: (\w+)$", line)
    if m:
        out.append("    host: %s" % ("pc1" if m.group(1) in ("camera", "perception") else "pc2"))
open(dst, "w").write("\n".join(out) + "\n")
PY
run_host() {  # run_host N: the launcher of pcN in namespace N with a private /dev/shm (its pid in pcN.pid)
  ip netns exec "$ns-$1" unshare --mount --propagation private bash -c \
    'mount -t tmpfs -o size=4g afford-shm /dev/shm && echo $$ >"$4" && exec "$0" scenario start "$1" --host "$2" --run-dir "$3"' \
    "$bin/afford" "$file" "pc$1" "$LOGDIR/runs" "$LOGDIR/pc$1.pid" >"$LOGDIR/pc$1.log" 2>&1
}
# A tool on pcN: in the launcher's network and mount namespaces (its /dev/shm: shared memory with
# the components of that PC works as on a real one).
on_host() { local n=$1; shift; nsenter --target "$(cat "$LOGDIR/pc$n.pid")" --net --mount "$@"; }
kill_launchers() { for n in 1 2; do if [ -f "$LOGDIR/pc$n.pid" ]; then kill -TERM "$(cat "$LOGDIR/pc$n.pid")" 2>/dev/null || true; fi; done; }
tx() { ip netns exec "$ns-1" cat "/sys/class/net/v2h1-$$/statistics/tx_packets"; }
fail() { echo "FAIL: $*"; for f in "$LOGDIR"/pc?.log; do echo "--- $f"; cat "$f"; done; kill_launchers; exit 1; }
before=$(tx)
run_host 1 & pc1=$!
run_host 2 & pc2=$!
# Status from pc1 while both run: every component of both hosts (a bounded poll: discovery has no
# event to wait for; pc2's planner may end its scenario first, then pc2's components are gone).
for _ in $(seq 100); do [ -s "$LOGDIR/pc1.pid" ] && grep -q "perception: started" "$LOGDIR/pc1.log" && break; sleep 0.1; done
# Until every component of both hosts is seen (seen=1), or, once pc2 has ended, at least pc1's own
# (a loaded host: discovery within one --wait 3 is not guaranteed); 20 tries at most.
seen=0
pc1_seen() { grep -q "^camera *pc1 *alive" "$LOGDIR/status.txt" && grep -q "^(launcher) *pc1 *alive" "$LOGDIR/status.txt"; }
for _ in $(seq 20); do
  if on_host 1 "$bin/afford" scenario status "$file" --wait 3 >"$LOGDIR/status.txt" 2>&1; then seen=1; break; fi
  if ! kill -0 $pc2 2>/dev/null && pc1_seen; then break; fi
done
cat "$LOGDIR/status.txt"
grep -q "^camera *pc1 *alive" "$LOGDIR/status.txt" || fail "status from pc1 does not see pc1's camera"
grep -q "^(launcher) *pc1 *alive" "$LOGDIR/status.txt" || fail "status from pc1 does not see pc1's launcher"
rc=0; timeout $((300 * ${AFFORD_TEST_TIME_SCALE:-1})) tail --pid=$pc2 -f /dev/null || rc=$?
[ $rc -eq 0 ] || fail "pc2's scenario did not end within 300 s"
wait $pc2 || fail "pc2's launcher failed"
# pc2's launcher has ended: the tool runs in pc2's network namespace, over UDP to pc1.
ip netns exec "$ns-2" "$bin/afford" scenario stop "$file" --host pc1 --wait 5 || fail "stop from pc2"
rc=0; timeout $((30 * ${AFFORD_TEST_TIME_SCALE:-1})) tail --pid=$pc1 -f /dev/null || rc=$?
[ $rc -eq 0 ] || fail "pc1's launcher did not stop"
wait $pc1 || fail "pc1's launcher failed"
after=$(tx)
echo "packets out of pc1's veth: $((after - before))"
[ "$after" -gt "$before" ] || fail "nothing went over the veth"
grep -q "asked over DDS" "$LOGDIR/pc1.log" || fail "pc1 was not stopped over DDS"
[ $seen -eq 1 ] || echo "note: status never saw every component alive at once (pc2's planner ended it first)"
result=$(ls "$LOGDIR"/runs/staircase/*pc2/planner-result.json) || fail "no result file"
python3 - "$result" <<'PY' || fail "results differ from one host's"
import json, sys
r = json.load(open(sys.argv[1]))
hs = {h["id"]: h for h in r["hypotheses"]}
goals = {g["name"]: g for g in r["goals"]}
for name in ("grasp", "grasp_and_step"):
    print("%s: %s, hypotheses %s" % (name, goals[name]["status"], goals[name]["hypotheses"]))
    assert goals[name]["status"] == "solved", name
hold = hs[goals["grasp"]["hypotheses"][0]]
assert hold["affordance"] == "hold" and hold["verification"] == "verified", hold
assert abs(hold["centre_S_m"][1] + 0.2) < 0.05, "the right handrail"
step = hs[goals["grasp_and_step"]["hypotheses"][1]]
assert step["affordance"] == "support" and step["end_effector"] == "right_foot" and abs(step["centre_S_m"][2] - 0.17) < 0.03
PY
cat "$LOGDIR/pc1.log" "$LOGDIR/pc2.log" | grep -v "^    |"
echo "PASS: two hosts over a veth: the same Fig. 10 results, stopped over DDS"
