# Heat maps of |e_u| (top) and |e_sigma| (bottom) over the reference rectangle at one time against the
# gold, on the gold's nx x ny grid: the SPH run (left) beside the FEM run of as many nodes (right, when
# hasfem = 1), one colour scale per row [0, umax] and [0, smax] (the maxima over the points the field
# norms count: a point within [fields] corner_radius of a clamped-free corner may lie above, drawn in
# the top colour).
# Columns: X Y eu_sph es_sph eu_fem es_fem (driver sets datafile, plottitle, hasfem, umax, smax; and may set
# lefttitle and righttitle, "SPH" and "FEM" unless set: reference/femmap draws two FEM level differences).
if (!exists("lefttitle")) lefttitle = "SPH"
if (!exists("righttitle")) righttitle = "FEM"
set multiplot layout 2,(hasfem ? 2 : 1) title plottitle
set size ratio -1
set autoscale fix
set xlabel "X"
set ylabel "Y"
set palette rgbformulae 30,31,32
clip(v, m) = v > m ? m : v
set cbrange [0:umax]
set title "|e_u|, ".lefttitle
plot datafile using 1:2:(clip($3, umax)) with image notitle
if (hasfem) {
    set title "|e_u|, ".righttitle
    plot datafile using 1:2:(clip($5, umax)) with image notitle
}
set cbrange [0:smax]
set title "|e_sigma|, ".lefttitle
plot datafile using 1:2:(clip($4, smax)) with image notitle
if (hasfem) {
    set title "|e_sigma|, ".righttitle
    plot datafile using 1:2:(clip($6, smax)) with image notitle
}
unset multiplot
