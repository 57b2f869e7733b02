#!/usr/bin/env bash
# Figs. 4, 8d and 9 of the paper from the shipped tools, into docs/img (or OUT_DIR):
#   Fig. 4: slices of the left hand's stability map S, manipulability map M (ref. 19) and their
#           product M*S (Eq. 3) at z = 1.0 m, best over every orientation, scaled to [0, 1];
#   Fig. 8d: the right hand's M*S projected onto the primitives of the staircase as the robot's
#           head sees it (robot_head_step), the six best poses of each primitive marked;
#   Fig. 9: the same for the right foot (stepping).
# Coarse maps (10 cm cells, 1.5 M samples, as the scenarios use), cached in build/paper-maps.
#   scripts/paper_figures.sh [OUT_DIR=docs/img]
set -euo pipefail
out=${1:-docs/img}
bin=${AFFORD_BIN:-build/bin}
robot=components/robot/models/armar4_like/armar4_like.yaml
maps=build/paper-maps
mkdir -p "$maps" "$out"
map() {  # map EEF KIND: generate (or keep) the coarse map, then print its file
  local f=$maps/$1-$2.afrm
  [ -e "$f" ] || "$bin/afford" reachability generate --robot "$robot" --eef "$1" --kind "$2" --coarse -j 2 -q -o "$f" >&2
  echo "$f"
}
fused() {  # fused EEF: M*S of the end effector
  local f=$maps/$1-fused.afrm
  "$bin/afford" reachability fuse --op product "$(map "$1" stability)" "$(map "$1" manipulability)" -o "$f" >&2
  echo "$f"
}
echo "== Fig. 4: S, M and M*S of the left hand at z = 1.0 m"
for kind in stability manipulability; do
  "$bin/afford" reachability slice "$(map left_hand $kind)" --at 1.0 --normalize --scale 12 -o "$out/fig4_left_hand_$kind.png"
done
"$bin/afford" reachability slice "$(fused left_hand)" --at 1.0 --normalize --scale 12 -o "$out/fig4_left_hand_fused.png"
echo "== Figs. 8d and 9: M*S of the right hand and foot on the staircase's primitives"
view=$(mktemp -d)
trap 'rm -rf "$view"' EXIT
g=$("$bin/afford" sim render components/sim/scenes/staircase.yaml --camera robot_head_step -o "$view/stairs.pcd")
g=${g##*frame: }
all="$(map right_hand stability),$(fused right_hand),$(map right_foot stability),$(fused right_foot)"
# The head camera in the stance frame of the staircase scenario (scenarios/staircase.yaml).
for eef in right_hand right_foot; do
  fig=$([ $eef = right_hand ] && echo fig8d || echo fig9)
  "$bin/afford" perceive "$view/stairs.pcd" --gravity "$g" --affordances --maps "$all" \
    --camera-position 0.05,0,1.55 --camera-look-at 0.75,0,0.5 --project "$out/${fig}_${eef}_fused.png" \
    --project-eef $eef --normalize | grep "^wrote"
done
