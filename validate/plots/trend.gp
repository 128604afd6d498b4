# Trend of one metric over the nightly runs (validate/sph-trend), one line per (case,
# resolution, variant). Columns per block: run index (0 = oldest run of the history), value,
# date, commit; the block title names case, resolution and variant. Colours repeat after 8
# lines, the dash pattern then changes.
# Driver sets datafile, plottitle, metric, nblocks, nruns, logy (1: log axis), xticsdef (a
# gnuplot tic list: "label" index, ...), ylo, yhi (a fixed y range only when ylo < yhi).
set title plottitle
set grid
set key outside right top
set xlabel "nightly run (date, commit)"
set ylabel metric
set xrange [-0.5:nruns - 0.5]
eval("set xtics rotate by 45 right (" . xticsdef . ")")
set bmargin 8
set lmargin 14
if (logy) { set logscale y; set format y "%.1e" }
if (ylo < yhi) { set yrange [ylo:yhi] }
plot for [i=0:nblocks-1] datafile index i using 1:2 with linespoints lw 1.5 pt (i % 13 + 1) ps 1.2 dt 1 + (i / 8) % 4 \
     lc (i + 1) title columnheader(1)
