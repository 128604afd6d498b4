# Heat maps of |e_u| (top) and |e_sigma| (bottom) over the reference rectangle at one time against the
# gold, on the gold's nx x ny grid: the SPH run (left) beside the FEM run of as many nodes (right, when
# hasfem = 1), one colour scale per row [0, umax] and [0, smax].
# Columns: X Y eu_sph es_sph eu_fem es_fem (driver sets datafile, plottitle, hasfem, umax, smax).
set multiplot layout 2,(hasfem ? 2 : 1) title plottitle
set size ratio -1
set autoscale fix
set xlabel "X"
set ylabel "Y"
set palette rgbformulae 30,31,32
set cbrange [0:umax]
set title "|e_u|, SPH"
plot datafile using 1:2:3 with image notitle
if (hasfem) {
    set title "|e_u|, FEM"
    plot datafile using 1:2:5 with image notitle
}
set cbrange [0:smax]
set title "|e_sigma|, SPH"
plot datafile using 1:2:4 with image notitle
if (hasfem) {
    set title "|e_sigma|, FEM"
    plot datafile using 1:2:6 with image notitle
}
unset multiplot
