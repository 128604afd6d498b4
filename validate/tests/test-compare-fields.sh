#!/usr/bin/env bash
# test-compare-fields.sh SPH_COMPARE WORKDIR: field files with known differences on the 2 x 2 grid of the
# unit square at t = 0, 1. The gold: u = (1 + t, 0), v = (1, 0), sigma_xx = 1. A: the gold except at t = 1
# ux + 0.5 at the corner (1, 1) (trapezoid weight 1/4: e_L2 = 0.25, e_max = 0.5, against max_t |u| = 2) and
# sxy + 0.5 everywhere (|e_sigma|^2 = 2 0.25 over area 1, against |sigma| = 1); its rows in another order.
# sph_compare --fields prints eu ev es eu_max ev_max es_max; over t <= 0.5 every error is 0. The comparison
# of a case with [fields] reads RUN.fields.csv beside RUN.csv (an error when missing; --grade leaves the
# rows out) and writes the norms per time to ROWS.fields.csv.
set -u
compare=$1 work=$2
rm -rf "$work"; mkdir -p "$work"
h=t,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz
{
  printf '# fields_grid: 2 x 2\n%s\n' $h
  for t in 0 1; do for p in "0,0" "1,0" "0,1" "1,1"; do printf '%s,%s,%s,0,1,0,1,0,0,0\n' $t "$p" $((1 + t)); done; done
} >"$work/gold.fields.csv"
cat >"$work/run.fields.csv" <<EOF
$h
1,1,1,2.5,0,1,0,1,0,0.5,0
1,0,0,2,0,1,0,1,0,0.5,0
0,0,0,1,0,1,0,1,0,0,0
1,1,0,2,0,1,0,1,0,0.5,0
0,1,0,1,0,1,0,1,0,0,0
0,0,1,1,0,1,0,1,0,0,0
1,0,1,2,0,1,0,1,0,0.5,0
0,1,1,1,0,1,0,1,0,0,0
0.5,0.5,0.5,9,9,9,9,9,9,9,9
EOF
grep -v '^1,1,1' "$work/run.fields.csv" >"$work/nopoint.fields.csv"
grep -v '^1,' "$work/run.fields.csv" >"$work/notime.fields.csv"
sed 's/^0,1,1,1,0/0,1,1,1x,0/' "$work/run.fields.csv" >"$work/badnum.fields.csv"
. "$(dirname "$0")/grade-test-lib.sh"
check() { # NAME WANT_RC WANT_OUTPUT COMMAND...
  local name=$1 want=$2 out=$3; shift 3
  got=$("$@" 2>"$work/stderr"); rc=$?
  if [ $rc -ne "$want" ] || [ "$got" != "$out" ]; then bad "$name" "exit $rc (want $want), '$got' (want '$out')"
  else ok "$name"; fi
}
says() { # NAME TEXT: the last command's stderr contains TEXT
  if grep -qF -- "$2" "$work/stderr"; then ok "$1"; else bad "$1" "stderr '$(cat "$work/stderr")' lacks '$2'"; fi
}
check fields 0 "1.250000e-01 0.000000e+00 7.071068e-01 2.500000e-01 0.000000e+00 7.071068e-01" \
  "$compare" --fields "$work/run.fields.csv" --against "$work/gold.fields.csv"
check fields_tmax 0 "0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00" \
  "$compare" --fields "$work/run.fields.csv" --against "$work/gold.fields.csv" --tmax 0.5
check missing_point 2 "" "$compare" --fields "$work/nopoint.fields.csv" --against "$work/gold.fields.csv"
says missing_point_says "nopoint.fields.csv: no point (1, 1) at t = 1"
check missing_time 2 "" "$compare" --fields "$work/notime.fields.csv" --against "$work/gold.fields.csv"
says missing_time_says "notime.fields.csv: no fields at t = 1"
check bad_number 2 "" "$compare" --fields "$work/badnum.fields.csv" --against "$work/gold.fields.csv"
says bad_number_says "badnum.fields.csv:9: column 'ux': '1x' is not a finite number"
check no_against 2 "" "$compare" --fields "$work/run.fields.csv"
check with_period 2 "" "$compare" --fields "$work/run.fields.csv" --against "$work/gold.fields.csv" --period ux

# --map 1: the pointwise differences at t = 1 relative to max_t of the gold's largest |u| (2) and |sigma| (1):
# eu = 0.5 / 2 at (1, 1), 0 elsewhere; es = sqrt(2 0.25) everywhere; every point counted (no case)
check map 0 "1.250000e-01 0.000000e+00 7.071068e-01 2.500000e-01 0.000000e+00 7.071068e-01" \
  "$compare" --fields "$work/run.fields.csv" --against "$work/gold.fields.csv" --map 1 -o "$work/map.dat"
want=$(printf '%s\n' '0 0 0.000000000e+00 7.071067812e-01 1' '1 0 0.000000000e+00 7.071067812e-01 1' '' \
  '0 1 0.000000000e+00 7.071067812e-01 1' '1 1 2.500000000e-01 7.071067812e-01 1' '')
got=$(grep -v '^#' "$work/map.dat" 2>/dev/null)
if [ "$got" != "$want" ] || [ -e "$work/map.dat.tmp" ]; then bad map_points "map.dat holds '$got'"
else ok map_points; fi
ff=(--fields "$work/run.fields.csv" --against "$work/gold.fields.csv")
check map_no_time 2 "" "$compare" "${ff[@]}" --map 0.5 -o "$work/m2.dat"
says map_no_time_says "has no field time 0.5"
check map_bad_time 2 "" "$compare" "${ff[@]}" --map nan -o "$work/m2.dat"
says map_bad_time_says "--map nan: expected a finite time >= 0"
[ ! -e "$work/m2.dat" ] && ok map_nothing_written || bad map_nothing_written "m2.dat written on an error"
check map_no_out 2 "" "$compare" "${ff[@]}" --map 1
check out_no_map 2 "" "$compare" "${ff[@]}" -o "$work/m2.dat"
check map_series 2 "" "$compare" --series "$work/run.fields.csv" --against "$work/gold.fields.csv" --map 1 \
  -o "$work/m2.dat"

# the comparison of a case with [fields] (the synthetic case of grade-test-lib.sh, judged over t <= 3): the
# probe series equal, the field rows from the field files
synth_case "$work"
printf '[fields]\nnx = 2\nny = 2\n' >>"$work/cases/synth.ini"
synth_gold "$work"
series 1 0 0 >"$work/run.csv"
cp "$work/reference/gold/synth.csv" "$work/gold.csv"
printf '# est_err_field_u_window: 1e-4\n' | cat - "$work/gold.fields.csv" >"$work/g" && mv "$work/g" "$work/gold.fields.csv"
cmp=("$compare" --case "$work/cases/synth.ini" --run "$work/run.csv" --gold "$work/gold.csv" --particles 441 --kernel corrected)
"${cmp[@]}" -o "$work/rows.csv" >/dev/null 2>"$work/stderr"; rc=$?
row=$(grep '^synth,441,corrected,eu_field,' "$work/rows.csv" 2>/dev/null | cut -d, -f5-8)
if [ $rc -ne 0 ] || [ "$row" != "1.250000000e-01,,gold fields (4 points),1.000000000e-04" ]; then
  bad rows "exit $rc, eu_field row '$row' ($(cat "$work/stderr"))"
else ok rows; fi
near rows_full "$(row "$work/rows.csv" eu_field_full)" 0.125 1e-9
per_t=$(grep '^1,' "$work/rows.fields.csv" 2>/dev/null | cut -d, -f1-5)
if [ "$per_t" != "1,2.500000000e-01,2.000000000e+00,5.000000000e-01,2.000000000e+00" ]; then
  bad rows_fields "the t = 1 line of rows.fields.csv is '$per_t'"
else ok rows_fields; fi
mv "$work/run.fields.csv" "$work/away.fields.csv"
check run_fields_missing 2 "" "${cmp[@]}"
says run_fields_missing_says "run.fields.csv: the run's field file is missing"
"$compare" --grade --case "$work/cases/synth.ini" --run "$work/run.csv" --gold "$work/gold.csv" -o "$work/grade.csv" \
  >/dev/null 2>"$work/stderr"; rc=$?
if [ $rc -ne 0 ] || grep -q ',eu_field,' "$work/grade.csv" || [ -e "$work/grade.fields.csv" ]; then
  bad grade_without_fields "exit $rc ($(cat "$work/stderr"))"
else ok grade_without_fields; fi
[ $fails -eq 0 ]
