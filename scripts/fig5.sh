#!/usr/bin/env bash
# Fig. 5 of the paper on this machine: the fill level of the right hand's stability map over time,
# generated with 1 and with 2 threads, and by 2 processes (`--part 1/2`, `--part 2/2`, one thread
# each, as on two PCs) merged at checkpoints. Writes the CSVs and fig5.png into OUT_DIR.
#   scripts/fig5.sh [MINUTES=3] [OUT_DIR=build/fig5]        (~3.5 x MINUTES of wall time)
# Needs gnuplot (Debian: gnuplot-nox) for the picture; the CSVs are written without it.
set -euo pipefail
minutes=${1:-3} out=${2:-build/fig5}
bin=${AFFORD_BIN:-build/bin}
robot=components/robot/models/armar4_like/armar4_like.yaml
# The grid of performance.md's 15-minute map (5 cm cells, 2700 orientations: 273 M cells).
gen=("$bin/afford" reachability generate --robot "$robot" --eef right_hand --samples 100000000000
     --min -1.2 -1.3 0 --max 1.3 1.0 2.2 -q)
mkdir -p "$out"
for j in 1 2; do
  echo "== $j thread(s), $minutes min"
  rm -f "$out/threads$j.afrm" "$out/fill_threads$j.csv"
  "${gen[@]}" -j "$j" --minutes "$minutes" -o "$out/threads$j.afrm" --fill-log "$out/fill_threads$j.csv"
done
echo "== 2 processes, merged at checkpoints"
rm -f "$out"/part?.afrm "$out/merged.afrm"
echo "elapsed_s,samples,filled" > "$out/fill_2processes.csv"
start=$(date +%s.%N) done_min=0
for at in 0.25 0.5 1 2 "$minutes"; do
  step=$(python3 -c "print(max(0.0, $at - $done_min))")
  [ "$step" = "0.0" ] && continue
  for k in 1 2; do
    "${gen[@]}" -j 1 --part "$k/2" --minutes "$step" --resume -o "$out/part$k.afrm" &
  done
  wait
  done_min=$at
  # Wall time of the generation alone: the merge and the info below are not the processes' work.
  now=$(date +%s.%N)
  "$bin/afford" reachability merge "$out/part1.afrm" "$out/part2.afrm" -o "$out/merged.afrm" 2>/dev/null
  python3 - "$out" "$start" "$now" <<'PY'
import json, subprocess, sys, os
out, start, now = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
j = json.loads(subprocess.check_output([os.environ.get("AFFORD_BIN", "build/bin") + "/afford", "reachability", "info", out + "/merged.afrm", "--json"]))
with open(out + "/fill_2processes.csv", "a") as f:
    f.write("%.1f,%d,%d\n" % (now - start, j["samples"], j["filled"]))
print("  %.1f s: %d samples, %d cells filled" % (now - start, j["samples"], j["filled"]))
PY
  # The next stage's clock starts after the merge.
  start=$(python3 -c "print($start + $(date +%s.%N) - $now)")
done
command -v gnuplot >/dev/null || { echo "no gnuplot: CSVs in $out"; exit 0; }
gnuplot <<GP
set terminal pngcairo size 900,540 font "sans,11" noenhanced
set output "$out/fig5.png"
set datafile separator ","
set key top left
set grid
set title "Fill level of the right hand's stability map (Fig. 5), this machine"
set xlabel "time (min)"
set ylabel "filled cells (millions)"
plot "$out/fill_threads1.csv" every ::1 using (\$1/60):(\$3/1e6) with lines lw 2 title "1 thread", \
     "$out/fill_threads2.csv" every ::1 using (\$1/60):(\$3/1e6) with lines lw 2 title "2 threads", \
     "$out/fill_2processes.csv" every ::1 using (\$1/60):(\$3/1e6) with linespoints lw 2 pt 7 title "2 processes (--part), merged"
GP
echo "wrote $out/fig5.png"
