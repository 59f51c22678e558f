#!/usr/bin/env bash
# Draws the chart of `flarelab flare paraxial-compare --dat FILE` with gnuplot (gnuplot-nox, scripts/setup.sh):
# per ghost the sprite's size error and centre error against the sun angle (clipped points hollow), and the
# medians over the unclipped ghosts; PNG beside the data (or OUT.png).
#   scripts/plot_paraxial.sh FILE.dat [OUT.png]
set -euo pipefail
dat=${1:?usage: plot_paraxial.sh FILE.dat [OUT.png]}
out=${2:-${dat%.dat}.png}
command -v gnuplot >/dev/null || { echo "plot_paraxial.sh: gnuplot not found (scripts/setup.sh installs gnuplot-nox)" >&2; exit 1; }
title=$(sed -n 's/^# flarelab flare paraxial-compare --lens \([^ ]*\).*/\1/p' "$dat" | head -1 | xargs -r basename)
blocks=$(awk 'BEGIN{n=0; blank=0} /^[[:space:]]*$/{blank++; next} {if (blank>=2) n++; blank=0} END{print n}' "$dat")
gnuplot <<GP
set terminal pngcairo size 1200,560 font 'sans,10' noenhanced
set output '$out'
set multiplot layout 1,2 title "paraxial sprites against the traced ghosts: $title (hollow: clipped by a clear aperture)"
set grid; set key outside right top; set xlabel 'sun angle off the axis, degrees'
set ylabel 'size error: sprite rms / traced rms - 1, %'
set yrange [-100:100]
plot for [i=1:$blocks] '$dat' index i using 1:(\$4 > 1 ? 1/0 : \$2) with linespoints pt 7 ps 0.7 title columnheader(1), \
     for [i=1:$blocks] '$dat' index i using 1:(\$4 > 1 ? \$2 : 1/0) with points pt 6 ps 0.7 lc i notitle, \
     '$dat' index 0 using 1:2 with lines lw 3 lc rgb 'black' title 'median |error|'
set ylabel 'centre error / max(distance from the centre, rms), %'
set yrange [0:100]
plot for [i=1:$blocks] '$dat' index i using 1:(\$4 > 1 ? 1/0 : \$3) with linespoints pt 7 ps 0.7 title columnheader(1), \
     for [i=1:$blocks] '$dat' index i using 1:(\$4 > 1 ? \$3 : 1/0) with points pt 6 ps 0.7 lc i notitle, \
     '$dat' index 0 using 1:3 with lines lw 3 lc rgb 'black' title 'median'
unset multiplot
GP
echo "wrote $out"
