#!/usr/bin/env bash
# Draws the charts of `flarelab bench flare` and `flarelab bench stability` with gnuplot (Debian package
# gnuplot-nox, installed by scripts/setup.sh): for every chart-*.dat in DIR a chart of time against error
# (log scales, one series per method, the Pareto front dashed, the reference's noise dotted), for every
# stability-*.dat the error against the sun angle per method; each as PNG and SVG beside the data.
#   scripts/plot_bench.sh DIR
set -euo pipefail
dir=${1:?usage: plot_bench.sh DIR}
command -v gnuplot >/dev/null || { echo "plot_bench.sh: gnuplot not found (scripts/setup.sh installs gnuplot-nox)" >&2; exit 1; }
shopt -s nullglob
for dat in "$dir"/chart-*.dat "$dir"/stability-*.dat; do
    base=${dat%.dat}
    title=$(sed -n 's/^# title: //p' "$dat" | head -1 | sed 's/"/\\"/g')
    blocks=$(awk 'BEGIN{n=0; blank=0; data=0} /^[[:space:]]*$/{blank++; next} {if (blank>=2 && data) n++; blank=0; if ($0 !~ /^#/) data=1} END{print n+1}' "$dat")
    case $(basename "$dat") in
    chart-*)
        setup="set logscale xy; set xlabel 'wall time of a frame, ms (submitted and waited)'; set ylabel 'relative L1 of the whole flare'"
        plot="plot for [i=0:$((blocks - 3))] '$dat' index i using 1:2 with linespoints pt 7 ps 0.8 title columnheader(1), \
              '$dat' index $((blocks - 2)) using 1:2 with lines lw 2.5 dt 2 lc rgb 'black' title 'Pareto front', \
              '$dat' index $((blocks - 1)) using 1:2 with lines lw 1.5 dt 3 lc rgb 'gray40' title \"reference's noise\""
        ;;
    *)
        setup="set logscale y; set xlabel 'sun angle off the axis, degrees'; set ylabel 'relative L1 of the whole flare'"
        plot="plot for [i=0:$((blocks - 1))] '$dat' index i using 1:2 with linespoints pt 7 ps 0.8 title columnheader(1)"
        ;;
    esac
    for term in png svg; do
        if [ $term = png ]; then t="set terminal pngcairo size 1000,650 font 'sans,11' noenhanced"; else t="set terminal svg size 1000,650 font 'sans,11' noenhanced"; fi
        gnuplot -e "$t; set output '$base.$term'; set title \"$title\"; set grid; set key outside right top; $setup; $plot" 2> >(grep -v 'warning: Skipping data file with no valid points' >&2)
    done
    echo "$base.png $base.svg"
done
