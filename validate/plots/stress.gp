# Centre Cauchy stress sigma_xx, sigma_yy, sigma_xy, sigma_zz (t), one curve per run: the driver sets
# plottitle, nblocks, window and, for i = 1..nblocks, fileI (a run's CSV, read by column name) and titleI.
set multiplot layout 2,2 title sprintf("%s: Cauchy stress at the centre probe", plottitle)
set grid
set datafile separator ","
# the case's comparison window t <= window (0: none), a dotted vertical line
if (exists("window") && window > 0) \
    set arrow 1 from first window, graph 0 to first window, graph 1 nohead dt 3 lc rgb "gray30"
set key top right font ",8"
set xlabel "t"
set ylabel "sigma_xx"
plot for [i=1:nblocks] value(sprintf("file%d", i)) using "t":"sxx" with lines lw 1.2 title value(sprintf("title%d", i))
set ylabel "sigma_yy"
plot for [i=1:nblocks] value(sprintf("file%d", i)) using "t":"syy" with lines lw 1.2 title value(sprintf("title%d", i))
set ylabel "sigma_xy"
plot for [i=1:nblocks] value(sprintf("file%d", i)) using "t":"sxy" with lines lw 1.2 title value(sprintf("title%d", i))
set ylabel "sigma_zz"
plot for [i=1:nblocks] value(sprintf("file%d", i)) using "t":"szz" with lines lw 1.2 title value(sprintf("title%d", i))
unset multiplot
