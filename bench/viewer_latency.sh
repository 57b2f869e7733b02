#!/usr/bin/env bash
# afford-viewer under load (issue 19): the simulated camera's 640x480 clouds at RATE_HZ (10) to the
# viewer's page in headless Chromium, and perception beside it.
#  1. The page's own measurement: clouds per second drawn, the median latency from the viewer's DDS
#     reception to the page's drawing and from the cloud's stamp (the latter adds the simulator's
#     rendering and DDS), and how many clouds the page skipped to stay current.
#  2. The same latency at a protocol-only client (Foxglove's client in Node.js).
#  3. The pipeline with no client, with a client that subscribes to the clouds and reads nothing,
#     with the Node.js client and with the page open: afford-perception's output rate (`afford topic hz`) and its
#     processing time per frame, and the viewer's peak memory.
# docs/performance.md quotes it.
#   bash bench/viewer_latency.sh [build/bin]     # VIEWER_BENCH_SECONDS=30 VIEWER_BENCH_RATE_HZ=10
set -uo pipefail
bin=$(cd "${1:-build/bin}" && pwd)
here=$(cd "$(dirname "$0")/.." && pwd)
seconds=${VIEWER_BENCH_SECONDS:-30}
rate=${VIEWER_BENCH_RATE_HZ:-10}
web=$here/components/viewer/web
export AFFORD_DOMAIN=${AFFORD_DOMAIN:-77}
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$out"' EXIT
port=8797
"$bin/afford-viewer" --set port=$port --log-level warn >"$out/viewer.log" 2>&1 &
viewer=$!
"$bin/afford-sim-camera" --set scene="$here/components/sim/scenes/staircase.yaml" --set camera=front_2m \
  --set rate_hz="$rate" --log-level warn >"$out/camera.log" 2>&1 &
"$bin/afford-perception" >"$out/perception.log" 2>&1 &
perception=$!

# The perception's median processing time over the frames it logged since `from` (a line number).
processing() {
  sed -n "$1,\$p" "$out/perception.log" | sed -n 's/.* primitives in \([0-9.]*\) ms.*/\1/p' | sort -n |
    awk '{v[NR]=$1} END {if (NR) printf "%.1f ms (median of %d)", v[int((NR+1)/2)], NR; else print "-"}'
}
pipeline() {  # pipeline LABEL: perception's rate and processing over $seconds
  local from; from=$(($(wc -l <"$out/perception.log") + 1))
  local hz; hz=$("$bin/afford" topic hz afford/perception/primitives --duration "$seconds" 2>/dev/null |
    tail -2 | tr -s ' \t\n' ' ')
  echo "  $1: primitives ${hz:-none}; perception $(processing "$from")"
}

echo "camera 640x480 at ${rate} Hz (staircase, front_2m), ${seconds} s per measurement"
sleep 5  # the components' start, not a synchronisation
pipeline "no viewer client"
python3 "$here/tests/viewer/stalled_client.py" 127.0.0.1 $port afford/camera/points $((seconds + 5)) \
  >"$out/stalled.log" 2>&1 &
stalled=$!
pipeline "a client that reads nothing"
wait $stalled 2>/dev/null
# The protocol alone: Foxglove's client in Node.js, no decoding, no drawing.
node "$web/client_latency.mjs" "ws://127.0.0.1:$port" afford/camera/points "$seconds" >"$out/client.json" 2>&1 &
client=$!
pipeline "a Node.js Foxglove client"
wait $client
echo "  Node.js client: $(cat "$out/client.json")"
# The page as a user opens it (1280x800, antialiased), and small without multisampling (the
# software renderer of a headless Chromium without a GPU draws the cloud several times faster).
for view in "1280x800 ?" "640x480 ?aa=0&snapshot"; do
  set -- $view
  node "$web/latency.mjs" "http://127.0.0.1:$port/$2" "$seconds" "$1" >"$out/page.json" 2>"$out/page.err" &
  page=$!
  pipeline "the page open ($1 $2)"
  wait $page
  echo "  page $1 $2: $(cat "$out/page.json" 2>/dev/null || cat "$out/page.err")"
done
echo "  viewer peak memory: $(awk '/VmHWM/ {print $2 / 1024 " MB"}' /proc/$viewer/status)"
