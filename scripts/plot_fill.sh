#!/usr/bin/env bash
# Plots a fill-level log of `afford reachability generate --fill-log` as a PNG (like Fig. 5 of the
# paper): filled cells (millions) over time (minutes). Needs gnuplot (Debian: gnuplot-nox).
#   scripts/plot_fill.sh fill.csv fill.png ["title"]
set -euo pipefail
csv=$1 png=$2 title=${3:-"Fill level of the reachability map"}
command -v gnuplot >/dev/null || { echo "plot_fill.sh: gnuplot is missing (apt-get install gnuplot-nox)" >&2; exit 1; }
gnuplot <<GP
set terminal pngcairo size 900,540 font "sans,11" noenhanced
set output "$png"
set datafile separator ","
set key top left
set grid
set title "$title"
set xlabel "time (min)"
set ylabel "filled cells (millions)"
set y2label "samples (millions)"
set y2tics
set ytics nomirror
plot "$csv" every ::1 using (\$1/60):(\$3/1e6) with lines lw 2 title "filled cells", \
     "$csv" every ::1 using (\$1/60):(\$2/1e6) axes x1y2 with lines dt 2 title "samples drawn"
GP
echo "wrote $png"
