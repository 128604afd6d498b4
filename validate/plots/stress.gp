# Centre Cauchy stress sigma_xx, sigma_yy, sigma_xy, sigma_zz (t), one curve per series
# (driver sets datafile, plottitle, nblocks, window).
set multiplot layout 2,2 title sprintf("%s: Cauchy stress at the centre probe", plottitle)
set grid
# the case's comparison window t <= window (0: none), a dotted vertical line
if (exists("window") && window > 0) \
    set arrow 1 from first window, graph 0 to first window, graph 1 nohead dt 3 lc rgb "gray30"
set key top right font ",8"
set xlabel "t"
set ylabel "sigma_xx"
plot for [i=0:nblocks-1] datafile index i using 1:4 with lines lw 1.2 title columnheader(1)
set ylabel "sigma_yy"
plot for [i=0:nblocks-1] datafile index i using 1:5 with lines lw 1.2 title columnheader(1)
set ylabel "sigma_xy"
plot for [i=0:nblocks-1] datafile index i using 1:6 with lines lw 1.2 title columnheader(1)
set ylabel "sigma_zz"
plot for [i=0:nblocks-1] datafile index i using 1:7 with lines lw 1.2 title columnheader(1)
unset multiplot
