#!/usr/bin/env bash
# afford sim render | afford perceive: offline perception from the CLI; bad input exits 78 naming it.
set -euo pipefail
bin=$1 scenes=$2
source "$(dirname "$0")/../support/test_data.sh"
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=$("$bin/afford" sim render "$scenes/table.yaml" --camera front_1m -o "$tmp/table.pcd")
echo "$out" | grep -q "640 x 480" || fail "render: $out"
g=${out##*frame: }
json=$("$bin/afford" perceive "$tmp/table.pcd" --gravity "$g" --json)
# Without --gravity it says which gravity it assumed (a file has no IMU data).
"$bin/afford" perceive "$tmp/table.pcd" 2>&1 >/dev/null | grep -q "no --gravity given .*: gravity taken as 0,1,0" ||
  fail "no word on the assumed gravity"
python3 - "$json" <<'PY'
import json, sys
j = json.loads(sys.argv[1])
prims = j["primitives"]
assert j["input_points"] == 307200, j["input_points"]
kinds = [(p["type"], p["gravity_relation"]) for p in prims]
assert ("PRIMITIVE_PLANE", "GRAVITY_HORIZONTAL_UP") in kinds, kinds   # table top, floor
assert ("PRIMITIVE_PLANE", "GRAVITY_VERTICAL") in kinds, kinds        # wall
assert ("PRIMITIVE_CYLINDER", "GRAVITY_VERTICAL") in kinds, kinds     # can, mug, bottle
plane = next(p for p in prims if p["type"] == "PRIMITIVE_PLANE")
assert len(plane["coefficients"]) == 4 and len(plane["hull"]) >= 3 and plane["area"] > 0, plane
PY
# --gravity auto: the table top's normal, printed; the same classes as with the true gravity.
auto_err=$("$bin/afford" perceive --gravity auto "$tmp/table.pcd" --json 2>&1 >"$tmp/auto.json")
echo "$auto_err" | grep -q -- "--gravity auto: gravity taken as .* support plane" ||
  fail "--gravity auto did not say what it took: $auto_err"
python3 - "$g" "$auto_err" "$tmp/auto.json" <<'PY'
import json, math, re, sys
truth = [float(v) for v in sys.argv[1].split(",")]
took = [float(v) for v in re.search(r"taken as ([-0-9.]+),([-0-9.]+),([-0-9.]+)", sys.argv[2]).groups()]
cos = sum(a * b for a, b in zip(truth, took)) / math.hypot(*truth) / math.hypot(*took)
assert math.degrees(math.acos(min(1.0, cos))) < 1.0, (truth, took)
kinds = [p["gravity_relation"] for p in json.load(open(sys.argv[3]))["primitives"]]
assert "GRAVITY_HORIZONTAL_UP" in kinds and "GRAVITY_VERTICAL" in kinds, kinds
PY
expect_2() { set +e; "$@" >/dev/null 2>"$tmp/err"; rc=$?; set -e; [ "$rc" -ne 0 ] || fail "exit 0: $*"; }
expect_2 "$bin/afford" perceive "$tmp/table.pcd" --gravity up
grep -q "'up' is not a number\|x,y,z or auto" "$tmp/err" || fail "--gravity up: $(cat "$tmp/err")"
if stairs=$(test_data pointclouds/stairs_kinect_1347691665.301914845.pcd); then
  human=$("$bin/afford" perceive "$stairs" --gravity -0.053,0.621,0.782 --timing)
  echo "$human" | grep -q "horizontal_up" || fail "perceive (ascii .7 PCD): $human"
  echo "$human" | grep -q "timing (ms)" || fail "perceive --timing: $human"
fi
expect_78() {
  set +e
  err=$("$@" 2>&1); rc=$?
  set -e
  [ $rc -eq 78 ] || fail "$*: exit $rc, expected 78 ($err)"
  echo "$err"
}
# A PCD cut short: the rendered table's, and a real binary_compressed one.
head -c 100000 "$tmp/table.pcd" > "$tmp/cut.pcd"
expect_78 "$bin/afford" perceive "$tmp/cut.pcd" | grep -q "truncated" || fail "truncated PCD"
if office=$(test_data pointclouds/office1.pcd); then
  head -c 100000 "$office" > "$tmp/cut.pcd"
  expect_78 "$bin/afford" perceive "$tmp/cut.pcd" | grep -q "truncated" || fail "truncated real PCD"
fi
echo "not a point cloud" > "$tmp/bad.pcd"
expect_78 "$bin/afford" perceive "$tmp/bad.pcd" | grep -q "not a PCD file" || fail "malformed PCD"
expect_78 "$bin/afford" perceive "$tmp/table.pcd" --gravity 0,0,0 | grep -q "zero" || fail "zero gravity"
expect_78 "$bin/afford" perceive "$tmp/table.pcd" --set segmentation.cell_px=1 | grep -q "cell_px" || fail "bad parameter"
echo "bad: [1, 2" > "$tmp/bad.yaml"
expect_78 "$bin/afford" sim info "$tmp/bad.yaml" | grep -q "malformed YAML" || fail "malformed scene"
# --affordances: H and H_R offline (the swing door from the robot's head: lean on both wings; no maps
# given here, so H_R is empty; the process and scene tests use maps).
out=$("$bin/afford" sim render "$scenes/swing-door.yaml" --camera robot_head -o "$tmp/door.pcd")
aff=$("$bin/afford" perceive "$tmp/door.pcd" --gravity "${out##*frame: }" --affordances)
echo "$aff" | grep -q "H_R: 0 reachable" || fail "--affordances without maps: $aff"
[ "$(echo "$aff" | grep -c " lean ")" -ge 4 ] || fail "--affordances: lean on both wings for both hands: $aff"
"$bin/afford" perceive "$tmp/door.pcd" --gravity "${out##*frame: }" --affordances --json |
  python3 -c 'import json,sys; j=json.load(sys.stdin); assert len(j["hypotheses"]["hypotheses"]) >= 4, j["hypotheses"]'
echo "rules: [" > "$tmp/bad_rules.yaml"
expect_78 "$bin/afford" perceive "$tmp/door.pcd" --affordances --rules "$tmp/bad_rules.yaml" | grep -q "malformed YAML" ||
  fail "bad rules file"
# --project (Figs. 8d, 9): the right hand's map on the staircase's primitives as the head saw them.
"$bin/afford" reachability generate --robot "$scenes/../../robot/models/armar4_like/armar4_like.yaml" \
  --eef right_hand --coarse --samples 300000 -j 2 -q -o "$tmp/rh.afrm"
out=$("$bin/afford" sim render "$scenes/staircase.yaml" --camera robot_head_step -o "$tmp/stairs.pcd")
proj=$("$bin/afford" perceive "$tmp/stairs.pcd" --gravity "${out##*frame: }" --affordances --maps "$tmp/rh.afrm" \
  --camera-position 0.05,0,1.55 --camera-look-at 0.75,0,0.5 --project "$tmp/fig9.png" --normalize)
echo "$proj" | grep -q "wrote $tmp/fig9.png: the stability map of right_hand" || fail "--project: $proj"
python3 - "$tmp/fig9.png" <<'PY' || fail "--project: not a 640 x 480 PNG"
import struct, sys
b = open(sys.argv[1], "rb").read()
assert b[:8] == b"\x89PNG\r\n\x1a\n"
assert struct.unpack(">II", b[16:24]) == (640, 480), struct.unpack(">II", b[16:24])
PY
set +e; err=$("$bin/afford" perceive "$tmp/stairs.pcd" --gravity "${out##*frame: }" --affordances --project "$tmp/x.png" 2>&1); rc=$?; set -e
[ $rc -eq 64 ] && echo "$err" | grep -q "no map of 'right_hand'" || fail "--project without maps: exit $rc ($err)"
# afford ik solve: Fig. 10 from the CLI (the hold of the right handrail and a step on the first tread).
list=$("$bin/afford" ik solve "$scenes/staircase.yaml" --camera robot_head_step --stance 0.65,-0.25)
hold=$(echo "$list" | awk '$2 == "hold" && $3 == "right_hand" {print substr($1, 2); exit}')
step=$(echo "$list" | awk '$2 == "support" && $3 == "right_foot" && $NF == "m" && $0 ~ /\+0\.1[6-8]\)/ {print substr($1, 2); exit}')
[ -n "$hold" ] && [ -n "$step" ] || fail "ik solve: no hold or first-step hypothesis in: $list"
# (The IK's 2 s budget is for an uninstrumented build: stretched as every test's time.)
"$bin/afford" ik solve "$scenes/staircase.yaml" --camera robot_head_step --stance 0.65,-0.25 --hypotheses "$hold,$step" --json \
    --budget 2 |
  python3 -c 'import json,sys; j=json.load(sys.stdin); assert j["status"] == "solved" and all(r["satisfied"] for r in j["residuals"]), j'
set +e
err=$("$bin/afford" ik solve "$scenes/staircase.yaml" --camera robot_head_step --hypotheses 999 2>&1); rc=$?
set -e
[ $rc -eq 64 ] || fail "ik solve with an unknown hypothesis: exit $rc ($err)"
echo "perceive CLI: all checks passed"
