# Errors against the gold reference on log-log axes with the least-squares line (gsl_fit_linear);
# the slope is in each title. Columns per block: dx e e_fit (driver sets datafile, plottitle, nblocks).
set title sprintf("%s: convergence against the gold reference", plottitle)
set logscale xy
set grid
set xlabel "dx"
set ylabel "relative error"
set key outside right top
plot for [i=0:nblocks-1] datafile index i using 1:2 with points pt 7 ps 1.3 lc (i+1) title columnheader(1), \
     for [i=0:nblocks-1] datafile index i using 1:3 with lines lw 1.2 lc (i+1) notitle
