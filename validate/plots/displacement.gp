# Corner displacement ux(t) and uy(t), one curve per series (driver sets datafile, plottitle, nblocks).
set multiplot layout 2,1 title sprintf("%s: corner displacement", plottitle)
set grid
set key outside right top
set ylabel "ux"
unset xlabel
plot for [i=0:nblocks-1] datafile index i using 1:2 with lines lw 1.5 title columnheader(1)
set ylabel "uy"
set xlabel "t"
plot for [i=0:nblocks-1] datafile index i using 1:3 with lines lw 1.5 title columnheader(1)
unset multiplot
