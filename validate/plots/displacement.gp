# Corner displacement ux(t) and uy(t), one curve per run: the driver sets plottitle, nblocks, window and,
# for i = 1..nblocks, fileI (a run's CSV, read by column name) and titleI.
set multiplot layout 2,1 title sprintf("%s: corner displacement", plottitle)
set grid
set datafile separator ","
# the case's comparison window t <= window (0: none), a dotted vertical line
if (exists("window") && window > 0) \
    set arrow 1 from first window, graph 0 to first window, graph 1 nohead dt 3 lc rgb "gray30"
set key outside right top
set ylabel "ux"
unset xlabel
plot for [i=1:nblocks] value(sprintf("file%d", i)) using "t":"ux" with lines lw 1.5 title value(sprintf("title%d", i))
set ylabel "uy"
set xlabel "t"
plot for [i=1:nblocks] value(sprintf("file%d", i)) using "t":"uy" with lines lw 1.5 title value(sprintf("title%d", i))
unset multiplot
