# Corner displacement ux(t) and uy(t), one curve per series (driver sets datafile, plottitle, nblocks, window).
set multiplot layout 2,1 title sprintf("%s: corner displacement", plottitle)
set grid
# the case's comparison window t <= window (0: none), a dotted vertical line
if (exists("window") && window > 0) \
    set arrow 1 from first window, graph 0 to first window, graph 1 nohead dt 3 lc rgb "gray30"
set key outside right top
set ylabel "ux"
unset xlabel
plot for [i=0:nblocks-1] datafile index i using 1:2 with lines lw 1.5 title columnheader(1)
set ylabel "uy"
set xlabel "t"
plot for [i=0:nblocks-1] datafile index i using 1:3 with lines lw 1.5 title columnheader(1)
unset multiplot
