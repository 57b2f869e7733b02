#!/usr/bin/env bash
# Force-torque driver + board simulator on vcan0 at increasing poll rates: the highest rate held
# without loss, and the latency from the answer frame's kernel timestamp to the Wrench sample's
# publication. Runs where SocketCAN is (inside the vcan VM here):
#   tools/vcan-vm/run-in-vcan-vm.sh --share $PWD $PWD/build bash $PWD/bench/ft_bench.sh $PWD/build/bin
# Prints one JSON line per rate and a table; docs/performance.md quotes it.
set -uo pipefail
bin=${1:-build/bin}
seconds=${FT_BENCH_SECONDS:-5}
rates=${FT_BENCH_RATES:-"250 500 750 1000 1500 2000 3000 4000"}
iface=${FT_BENCH_INTERFACE:-vcan0}
export AFFORD_DOMAIN=${AFFORD_DOMAIN:-77}
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$out"' EXIT
printf "%8s %11s %9s %8s %8s %8s %8s %10s %10s\n" rate_hz achieved_hz overruns polls samples missing late median_us p99_us
for r in $rates; do
  "$bin/afford-ft-sim" --set interface="$iface" --set "wrench=[1, 2, -30, 0.1, 0.2, 0.3]" \
    --log-level warn >"$out/sim.log" 2>&1 &
  sim=$!
  "$bin/afford-ft-driver" --set interface="$iface" --set rate_hz="$r" --set duration_s="$seconds" \
    --set summary_file="$out/s.json" --log-level warn >"$out/driver.log" 2>&1
  kill -TERM $sim; wait $sim 2>/dev/null
  if [ ! -s "$out/s.json" ]; then
    echo "rate $r: the driver wrote no summary:"; cat "$out/driver.log"; continue
  fi
  python3 - "$out/s.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print("%8.0f %11.1f %9d %8d %8d %8d %8d %10.1f %10.1f" % (j["rate_hz"], j["sample_rate_hz"], j["overruns"],
      j["polls"], j["samples"], j["missing_answers"], j["late_frames"], j["latency_median_us"],
      j["latency_p99_us"]))
print("json", json.dumps(j), file=sys.stderr)
PY
done
