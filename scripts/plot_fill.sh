#!/usr/bin/env bash
# Plots a fill-level log of `afford reachability generate --fill-log` as a PNG (like Fig. 5 of the
# paper). Needs gnuplot (Debian: gnuplot-nox).
#   scripts/plot_fill.sh fill.csv fill.png ["title"] [time|samples]
# time (default): filled cells (millions) over wall time (minutes), with the samples drawn;
# samples: filled cells over samples drawn (billions), with the new cells per million samples (the
# marginal fill rate, which tends to 0 where the map saturates); use it for runs that were resumed,
# paused or shared the machine, whose wall time says little.
set -euo pipefail
csv=$1 png=$2 title=${3:-"Fill level of the reachability map"} x=${4:-time}
command -v gnuplot >/dev/null || { echo "plot_fill.sh: gnuplot is missing (apt-get install gnuplot-nox)" >&2; exit 1; }
case $x in
  time)
    plot='plot "'$csv'" every ::1 using ($1/60):($3/1e6) with lines lw 2 title "filled cells", \
               "'$csv'" every ::1 using ($1/60):($2/1e6) axes x1y2 with lines dt 2 title "samples drawn"'
    labels='set xlabel "time (min)"; set y2label "samples (millions)"' ;;
  samples)
    # The marginal rate over windows of 60 log lines (about a minute of generation).
    rate=$(mktemp)
    trap 'rm -f "$rate"' EXIT
    awk -F, 'NR > 1 { s[NR] = $2; f[NR] = $3; if (NR > 61 && s[NR] > s[NR-60]) printf "%f,%f\n", $2 / 1e9, (f[NR] - f[NR-60]) / ((s[NR] - s[NR-60]) / 1e6) }' "$csv" > "$rate"
    plot='plot "'$csv'" every ::1 using ($2/1e9):($3/1e6) with lines lw 2 title "filled cells", \
               "'$rate'" using 1:2 axes x1y2 with lines dt 2 title "new cells per million samples"'
    labels='set xlabel "samples drawn (billions)"; set y2label "new cells per million samples"' ;;
  *) echo "plot_fill.sh: x axis '$x' is not time or samples" >&2; exit 64 ;;
esac
gnuplot <<GP
set terminal pngcairo size 900,540 font "sans,11" noenhanced
set output "$png"
set datafile separator ","
set key top left
set grid
set title "$title"
$labels
set ylabel "filled cells (millions)"
set y2tics
set ytics nomirror
$plot
GP
echo "wrote $png"
