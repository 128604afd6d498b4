# Shared by test-grade.sh, test-grade-series.sh and test-html.sh (sourced): results, the reading of a rows
# file, a synthetic case with its gold and series.
fails=0
ok() { echo "ok $1"; }
bad() { echo "FAIL $1: $2"; fails=$((fails + 1)); }
# the value (row) and the verdict (row_verdict) of metric $2 in rows file $1
row() { awk -F, -v m="$2" '!/^#/ && $4 == m { print $5 }' "$1"; }
row_verdict() { awk -F, -v m="$2" '!/^#/ && $4 == m { print $9 }' "$1"; }
# near NAME GOT WANT RTOL: |GOT - WANT| <= RTOL |WANT|
near() {
  if awk -v g="$2" -v w="$3" -v r="$4" 'BEGIN { d = g - w; if (d < 0) d = -d; s = w < 0 ? -w : w; exit !(g != "" && d <= r * s) }'; then
    ok "$1"
  else bad "$1" "got '$2', want '$3' (rtol $4)"; fi
}

# synth_case DIR: DIR/cases/synth.ini, a unit square (mesh-free: its gold is synth_gold's) judged over t <= 3
synth_case() {
  mkdir -p "$1/cases" "$1/reference/gold"
  cat >"$1/cases/synth.ini" <<'INI'
[case]
name = synth
[geometry]
W = 1
H = 1
clamped = bottom
[material]
model = neo-hooke
rho0 = 1
mu = 1
k = 1
[initial]
vx = 0
vy = 0
[probes]
displacement = 1, 1
stress = 0.5, 0.5
[sph]
particles = 441
[time]
end = 5
output = 0.05
[thresholds]
window = 3
e_u.441 = 0.06
e_sigma = 0.25
balance = 1e-3
INI
}
# series(A, B, C): ux = A sin(wt), uy = 0.5 sin(2wt), stresses likewise with a phase C, E = K + U = 1 - B t/5
series() {
  awk -v a="$1" -v b="$2" -v c="$3" 'BEGIN {
    w = 2 * 3.141592653589793 / 5
    print "t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E"
    for (i = 0; i <= 100; i++) {
      t = i * 0.05; k = 0.6 + 0.2 * cos(t); u = 0.4 - 0.2 * cos(t) - b * t / 5
      printf "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0,%.17g\n", t, a * sin(w * t),
        0.5 * sin(2 * w * t), 3 * sin(w * t + c), -sin(w * t), 0.7 * sin(3 * w * t + c), 0.2 * sin(w * t), k, u, b * t / 5, k + u
    }
  }'
}
# synth_gold DIR: DIR/reference/gold/synth.csv, series(1, 0, 0) with its stated errors
synth_gold() {
  { printf '# code: sphsolid FEM reference\n# case: synth\n# est_err_u: 2e-3\n# est_err_sigma: 5e-3\n'
    printf '# est_window_tmax: 3\n# est_err_u_window: 1e-3\n# est_err_sigma_window: 4e-3\n'; series 1 0 0; } \
    >"$1/reference/gold/synth.csv"
}
