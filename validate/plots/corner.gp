# Path of the corner probe in the plane, one curve per run: the driver sets plottitle, nblocks and, for
# i = 1..nblocks, fileI (a run's CSV, read by column name) and titleI; it also chooses the terminal.
set title sprintf("%s: corner displacement, path in the plane", plottitle)
set xlabel "ux"
set ylabel "uy"
set size ratio -1
set grid
set datafile separator ","
set key outside right top
plot for [i=1:nblocks] value(sprintf("file%d", i)) using "ux":"uy" with lines lw 1.5 title value(sprintf("title%d", i))
