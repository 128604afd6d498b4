# The corner displacement ux(t) of every case on one figure: the elastic swing and the Maxwell
# cases' decay (the paper's 6.4). Columns per block: t ux; the block title names case and run.
set grid
set key outside right top
set xlabel "t"
set ylabel "u_x at the corner"
set title "corner displacement u_x(t), all cases"
plot for [i=0:nblocks-1] datafile index i using 1:2 with lines lw 1.5 title columnheader(1)
