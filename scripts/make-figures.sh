#!/usr/bin/env bash
# The paper's figures as afford-viewer's page draws them, into docs/img/viewer_*.png (docs/viewer.md
# "The paper's figures"): each scenario is started in the background, its page photographed by
# `afford snapshot` (headless Chromium), and stopped. Several minutes: the staircase scenario makes
# its maps once (cached), looks around, presses on the handrail and plans Fig. 10.
#   bash scripts/make-figures.sh [build/bin]
set -euo pipefail
bin=$(cd "${1:-build/bin}" && pwd)
here=$(cd "$(dirname "$0")/.." && pwd)
out=$here/docs/img
export AFFORD_DOMAIN=${AFFORD_DOMAIN:-79}
port=${AFFORD_FIGURES_PORT:-8790}
url=http://127.0.0.1:$port/
snap() { "$bin/afford" snapshot "$url" --size 1200x800 "$@"; }
start() { "$bin/afford" scenario start --detach "$1" --up-wait 0 --set viewer.port=$port; }
stop() { "$bin/afford" scenario stop "$1" >/dev/null 2>&1 || true; }

# Fig. 6: the table scene's affordances, as the robot before it sees them, and from above.
table=$here/scenarios/table.yaml
trap 'stop "$table"' EXIT
start "$table"
snap --view overview --need reachable,robot --timeout 600 -o "$out/viewer_fig6_table.png"
snap --view camera --need reachable -o "$out/viewer_fig6_table_camera.png"
stop "$table"

# Fig. 8-10: the staircase, which ends by itself once the planner is done (within a minute with
# its maps cached): each view is opened at its start and taken of the page's last state, when the
# scenario has ended (without the cloud: the last one may have come after the last fused frame,
# and the memory's surfaces are what the figure shows). What the robot believes after its head
# scan and the press (Fig. 8), the stepping hypotheses of the right foot (Fig. 9), and the planner's whole-body configurations as
# ghosts (Fig. 10: the hold of the handrail, and the hold with the right foot on the first tread).
at_end() {  # at_end SCENARIO SNAPSHOT-ARGS...: views taken when it ends, opened at its start
  local scenario=$1; shift
  trap "stop '$scenario'" EXIT
  start "$scenario"
  local pids=()
  while [ $# -gt 0 ]; do
    # shellcheck disable=SC2086
    snap --at-end --timeout 1200 $1 & pids+=($!)
    shift
  done
  local rc=0
  for p in "${pids[@]}"; do wait "$p" || rc=1; done
  stop "$scenario"
  trap - EXIT
  return $rc
}
rc=0
at_end "$here/scenarios/staircase.yaml" \
  "--view overview --source memory --need reachable,robot --hide cloud -o $out/viewer_fig8_staircase.png" \
  "--view overview --source memory --only support:right_foot --need reachable --hide cloud,ghosts -o $out/viewer_fig9_stepping.png" \
  "--view robot --source memory --need ghosts,robot --hide cloud -o $out/viewer_fig10_staircase_ik.png" || rc=1

# Fig. 12: the swing-door experiment. Its scenario reads the wrist sensor over CAN; on a PC
# without CAN (this kernel has no vcan: its test runs in the vcan VM) a copy of it without the two
# CAN components reads the contact simulation's wrench directly (afford/sim/ft/applied_wrench, the
# one the simulated board would send), so the pushes, the decisions and the picture are the same.
door=$(mktemp --suffix=.yaml -p "$here/scenarios" .swing-door-figure.XXXXXX)
python3 - "$here/scenarios/swing-door.yaml" "$door" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
can = {"ft_board", "ft_driver"}
s["components"] = [c for c in s["components"] if c["name"] not in can]
for c in s["components"]:
    after = [a for a in c.get("after", []) if a not in can]
    if after:
        c["after"] = after
    else:
        c.pop("after", None)
    if c["name"] == "verify":
        c["params"]["wrench_topic"] = "afford/sim/ft/applied_wrench"
yaml.safe_dump(s, open(sys.argv[2], "w"), sort_keys=False)
PY
at_end "$door" \
  "--view robot --source memory --need verified,robot --hide cloud --panel -o $out/viewer_fig12_swing_door.png" || rc=1
rm -f "$door"
ls -l "$out"/viewer_*.png
exit $rc
