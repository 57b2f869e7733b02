#!/usr/bin/env bash
# Latency from a cloud to an updated belief (issue 18): on the staircase, the simulated robot's head
# camera (the robot at (-0.1, -0.05) facing the stairs, neck pitched 0.6 rad down onto the treads)
# -> afford-perception -> afford-affordances (the right hand's and foot's coarse maps) ->
# afford-memory, at RATE_HZ for SECONDS. The cloud's stamp is its render time; the latency ends
# when afford-memory has published the belief fused with it. Prints afford-memory's summary (median
# and p95 over the run); docs/performance.md quotes it.
#   bash bench/memory_latency.sh [build/bin]      # MEMORY_BENCH_SECONDS=60 MEMORY_BENCH_RATE_HZ=2
set -uo pipefail
bin=${1:-build/bin}
seconds=${MEMORY_BENCH_SECONDS:-60}
rate=${MEMORY_BENCH_RATE_HZ:-2}
here=$(cd "$(dirname "$0")/.." && pwd)
robot=$here/components/robot/models/armar4_like/armar4_like.yaml
cache=${XDG_CACHE_HOME:-$HOME/.cache}/afford
export AFFORD_DOMAIN=${AFFORD_DOMAIN:-78}
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$out"' EXIT
mkdir -p "$cache"
maps=()
for eef in right_hand right_foot; do  # made once, as the staircase scenario does
  m=$cache/armar4_like-$eef-coarse.afrm
  "$bin/afford" reachability generate --robot "$robot" --eef $eef --coarse -j 2 -q --resume -o "$m" ||
    { echo "memory_latency: cannot make the $eef map" >&2; exit 1; }
  maps+=("$m")
done
echo "staircase, head camera at ${rate} Hz for ${seconds} s: perception -> affordances -> memory"
"$bin/afford-memory" --set summary_file="$out/summary.json" >"$out/memory.log" 2>&1 &
memory=$!
"$bin/afford-affordances" --set "maps=[${maps[0]}, ${maps[1]}]" --log-level warn >"$out/aff.log" 2>&1 &
"$bin/afford-perception" --log-level warn >"$out/perception.log" 2>&1 &
"$bin/afford-sim-robot" --set "stance=[-0.1, -0.05, 0]" --set "posture=[neck_pitch=0.6]" \
  --log-level warn >"$out/robot.log" 2>&1 &
"$bin/afford-sim-camera" --set scene="$here/components/sim/scenes/staircase.yaml" \
  --set mount=head_camera --set rate_hz="$rate" --log-level warn >"$out/camera.log" 2>&1 &
sleep "$seconds"  # the measurement's length, not a synchronisation
kill -TERM $memory
wait $memory
if [ ! -s "$out/summary.json" ]; then
  echo "memory_latency: afford-memory wrote no summary:" >&2; cat "$out/memory.log" >&2; exit 1
fi
grep "cloud -> belief" "$out/memory.log" | tail -1
cat "$out/summary.json"
