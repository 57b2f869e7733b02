#!/usr/bin/env bash
# afford robot info|fk on the bundled robot and a third-party one; bad input exits 78 naming it.
set -euo pipefail
bin=$1 models=$2 descriptions=$3
source "$(dirname "$0")/../support/test_data.sh"
M=$models/armar4_like
fail() { echo "FAIL: $*"; exit 1; }
out=$("$bin/afford" robot info "$M/armar4_like.urdf" -d "$M/armar4_like.yaml")
echo "$out" | grep -q "31 DOF" || fail "info: no '31 DOF'"
echo "$out" | grep -q "support polygon: 4 vertices" || fail "info: no support polygon"
json=$("$bin/afford" robot fk "$M/armar4_like.urdf" -d "$M/armar4_like.yaml" --frame right_foot --root left_foot --json)
# The right sole stands 0.2 m to the right of the left one, at the same height, at the rest posture.
python3 - "$json" <<'PY'
import json, sys
j = json.loads(sys.argv[1])
x, y, z = j["pose"]["position"]
assert abs(x) < 1e-9 and abs(y + 0.2) < 1e-9 and abs(z) < 1e-9, j["pose"]
assert 0 < j["stability_index"] <= 1, j
PY
if talos=$(test_data robots/talos_full_v2.urdf); then
  "$bin/afford" robot info "$talos" -d "$descriptions/talos.yaml" --json |
    python3 -c 'import json,sys; j=json.load(sys.stdin); assert j["dof"] == 32 and abs(j["total_mass_kg"] - 93.34) < 0.01, j'
fi
set +e
err=$("$bin/afford" robot fk "$M/armar4_like.urdf" --frame l_wing 2>&1); rc=$?
set -e
[ $rc -eq 78 ] || fail "unknown frame: exit $rc, expected 78"
echo "$err" | grep -q "no link or frame 'l_wing'" || fail "unknown frame: $err"
set +e
err=$("$bin/afford" robot fk "$M/armar4_like.urdf" --frame r_tcp --q r_elbow=NaN 2>&1); rc=$?
set -e
[ $rc -eq 78 ] || fail "NaN joint value: exit $rc"
echo "1 passed, 0 failed"
