#!/usr/bin/env bash
# Installs what is missing, builds, and runs the most complete pipeline there is so far: the
# simulated RGB-D camera on the staircase scene (Fig. 8) and perception turning its clouds into
# planes and cylinders, plus the example talker and listener, on a DDS domain of their own,
# inspected with the `afford` CLI as a user would. Everything stays on this machine (loopback +
# shared memory).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
bin=build/bin
export AFFORD_DOMAIN=${AFFORD_DOMAIN:-42}
pids=()
trap 'kill -TERM "${pids[@]}" 2>/dev/null; wait' EXIT
echo "== starting afford-example-listener and afford-example-talker on DDS domain $AFFORD_DOMAIN"
"$bin/afford-example-listener" --name listener & pids+=($!)
"$bin/afford-example-talker" --name talker --set rate_hz=20 & pids+=($!)
echo "== afford component list"
"$bin/afford" component list --wait 3
echo "== afford topic list -v"
"$bin/afford" topic list -v --wait 2
echo "== afford topic echo afford/examples/pose -n 2"
"$bin/afford" topic echo afford/examples/pose -n 2
echo "== afford topic hz afford/examples/pose --duration 2"
"$bin/afford" topic hz afford/examples/pose --duration 2
echo "== afford topic echo afford/system/parameters -n 1 (state topic: late joiners get it)"
"$bin/afford" topic echo afford/system/parameters -n 1
echo "== starting afford-sim-camera (staircase, 2 m) and afford-perception"
"$bin/afford-sim-camera" --name camera --set scene=components/sim/scenes/staircase.yaml --set camera=front_2m \
  --set rate_hz=5 & pids+=($!)
"$bin/afford-perception" --name perception & pids+=($!)
echo "== afford topic hz afford/perception/primitives --duration 3"
"$bin/afford" topic hz afford/perception/primitives --duration 3
echo "== the primitives of one frame (afford topic echo afford/perception/primitives -n 1 --json)"
frame=$(mktemp)
"$bin/afford" topic echo afford/perception/primitives -n 1 --json --full > "$frame"
python3 - "$frame" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
print("%d primitives in %.1f ms (frame %d)" % (len(m["primitives"]), m["processing_ms"], m["header"]["seq"]))
for p in m["primitives"]:
    kind = p["type"].split("_")[-1].lower()
    rel = p["gravity_relation"].replace("GRAVITY_", "").lower()
    size = "r = %.3f m, length %.2f m" % (p["radius"], p["length"]) if kind == "cylinder" else "%.2f m2" % p["area"]
    print("  #%-3d %-8s %-16s %s" % (p["id"], kind, rel, size))
PY
rm -f "$frame"
echo "== stopping the components (SIGTERM)"
