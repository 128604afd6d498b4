# Path of the corner probe in the plane, one curve per run: the driver sets plottitle, nblocks and, for
# i = 1..nblocks, fileI (a run's CSV, read by column name) and titleI; it also chooses the terminal.
set title sprintf("%s: corner displacement, path in the plane", plottitle)
set xlabel "ux"
set ylabel "uy"
set grid
set datafile separator ","
# equal axes show the path's true shape, unless one span is over 5 times the other (the plate's tip
# moves mostly in y): then each axis gets its own scale
xspan = 0; yspan = 0
do for [i=1:nblocks] {
  stats value(sprintf("file%d", i)) using "ux":"uy" nooutput
  xspan = (STATS_max_x - STATS_min_x > xspan) ? STATS_max_x - STATS_min_x : xspan
  yspan = (STATS_max_y - STATS_min_y > yspan) ? STATS_max_y - STATS_min_y : yspan
}
if (xspan <= 5 * yspan && yspan <= 5 * xspan) { set size ratio -1 }
set key outside right top
plot for [i=1:nblocks] value(sprintf("file%d", i)) using "ux":"uy" with lines lw 1.5 title value(sprintf("title%d", i))
