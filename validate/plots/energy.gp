# Energies K, U, E = K + U, the dissipation D and E + D + Whg per kernel (SPEC 6.3: standard vs
# corrected; Maxwell: E decays while E + D stays), and below on a log axis the balance residual
# |E + D + Whg - E0|/E0 (solid) and the plain drift |E - E0|/E0 (dashed).
# Columns per block: t K U E balance drift D E+D+Whg (driver sets datafile, plottitle, nblocks).
set multiplot layout 2,1 title sprintf("%s: energy", plottitle)
set grid
set key outside right top
unset xlabel
set ylabel "energy"
plot for [i=0:nblocks-1] datafile index i using 1:4 with lines lw 2 lc 1 dt i+1 title columnheader(4), \
     for [i=0:nblocks-1] datafile index i using 1:2 with lines lw 1.2 lc 2 dt i+1 title columnheader(2), \
     for [i=0:nblocks-1] datafile index i using 1:3 with lines lw 1.2 lc 3 dt i+1 title columnheader(3), \
     for [i=0:nblocks-1] datafile index i using 1:7 with lines lw 1.2 lc 4 dt i+1 title columnheader(7), \
     for [i=0:nblocks-1] datafile index i using 1:8 with lines lw 2 lc 7 dt i+1 title columnheader(8)
set logscale y
set format y "%.0e"
set xlabel "t"
set ylabel "relative residual"
plot for [i=0:nblocks-1] datafile index i using 1:5 with lines lw 1.5 lc (i+1) dt 1 title columnheader(5), \
     for [i=0:nblocks-1] datafile index i using 1:6 with lines lw 1 lc (i+1) dt 2 title columnheader(6)
unset multiplot
