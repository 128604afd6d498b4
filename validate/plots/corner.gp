# Path of the corner probe in the plane, one curve per series of DATAFILE (set by the driver with
# datafile, plottitle, nblocks; the driver also chooses the terminal and output).
set title sprintf("%s: corner displacement, path in the plane", plottitle)
set xlabel "ux"
set ylabel "uy"
set size ratio -1
set grid
set key outside right top
plot for [i=0:nblocks-1] datafile index i using 2:3 with lines lw 1.5 title columnheader(1)
