# Field errors over time against the gold (SPEC section 7, Field errors): the L2 error of u (top) and of
# sigma (bottom) on the gold's grid, each relative to max_t of the gold's L2 norm (the rows eu_field and
# esigma_field are the maxima of these curves), one curve per SPH run and per matched FEM run.
# Columns per block: t eu es (driver sets datafile, plottitle, nblocks).
set multiplot layout 2,1 title sprintf("%s: field errors against the gold", plottitle)
set grid
set key outside right top font ",8"
# a log axis where the errors have a positive value (a run equal to the gold has none)
unset xlabel
stats datafile using 2 nooutput
if (STATS_max > 0) { set logscale y; set format y "%.0e" }
set ylabel "e_L2(u)(t) / max_t |u_gold|_L2"
plot for [i=0:nblocks-1] datafile index i using 1:2 with lines lw 1.5 lc (i+1) title columnheader(1)
stats datafile using 3 nooutput
if (STATS_max > 0) { set logscale y; set format y "%.0e" } else { unset logscale y; set format y "%g" }
set xlabel "t"
set ylabel "e_L2(sigma)(t) / max_t |sigma_gold|_L2"
plot for [i=0:nblocks-1] datafile index i using 1:3 with lines lw 1.5 lc (i+1) title columnheader(1)
unset multiplot
