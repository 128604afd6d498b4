# Energy of the main formulation variants at one resolution (the paper's 6.3, done properly):
# E/E0 - 1 with E = K + U (solid) and (E + D + Whg)/E0 - 1 (dashed), one colour per variant.
# Upper panel linear, in percent (shows percent-level drifts); lower panel the absolute values on a
# log axis (shows 1e-6 ones). Columns per block: t E/E0-1 (E+D+Whg)/E0-1.
# Driver sets datafile, plottitle, nblocks, notes (variants that broke down: not plotted).
if (!exists("notes")) notes = ""
set multiplot layout 2,1 title (strlen(notes) > 0 ? sprintf("%s: energy of the variants\n(%s)", plottitle, notes) \
                                                  : sprintf("%s: energy of the variants", plottitle))
set grid
set key outside right top font ",8"
unset xlabel
set ylabel "E/E0 - 1 (%)"
plot for [i=0:nblocks-1] datafile index i using 1:(100*$2) with lines lw 1.5 lc (i+1) dt 1 title columnheader(2), \
     for [i=0:nblocks-1] datafile index i using 1:(100*$3) with lines lw 1 lc (i+1) dt 2 title columnheader(3)
set logscale y
set format y "%.0e"
set xlabel "t"
set ylabel "|E/E0 - 1|"
plot for [i=0:nblocks-1] datafile index i using 1:(abs($2) > 0 ? abs($2) : 1/0) with lines lw 1.5 lc (i+1) dt 1 \
         title columnheader(2), \
     for [i=0:nblocks-1] datafile index i using 1:(abs($3) > 0 ? abs($3) : 1/0) with lines lw 1 lc (i+1) dt 2 \
         title columnheader(3)
unset multiplot
