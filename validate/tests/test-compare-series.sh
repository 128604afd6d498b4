#!/usr/bin/env bash
# test-compare-series.sh SPH_COMPARE FEMDIFF WORKDIR: sph_compare --series on two series with known
# differences (u_a - u_b = 0, (3,0), (0,-8) against |u_b| = 0, 4, 6; the stress differs by xy = 1,
# counted twice, then zz = -2, against ||sigma_b|| = 1, 2, 2; E_a = K + U = 2, 3, 4), over every time
# and over t <= 1, printed "%.6e"; femdiff prints the same; other output times are an error (exit 2).
set -u
compare=$1 femdiff=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
h=t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E
printf '%s\n0,0,0,1,0,0,0,1,1,0,0,2\n1,3,4,0,2,1,0,1,2,0,0,3\n2,6,8,0,0,0,0,2,2,0,0,4\n' $h >"$work/a.csv"
printf '# case: any\n%s\n0,0,0,1,0,0,0,1,1,0,0,2\n1,0,4,0,2,0,0,1,1,0,0,2\n2,6,0,0,0,0,2,1,1,0,0,2\n' $h >"$work/b.csv"
printf '%s\n0,0,0,1,0,0,0,1,1,0,0,2\n1,0,4,0,2,0,0,1,1,0,0,2\n2.5,6,0,0,0,0,2,1,1,0,0,2\n' $h >"$work/c.csv"
fails=0
check() { # NAME WANT_RC WANT_OUTPUT COMMAND...
  local name=$1 want=$2 out=$3; shift 3
  got=$("$@" 2>/dev/null); rc=$?
  if [ $rc -ne "$want" ] || [ "$got" != "$out" ]; then echo "FAIL $name: exit $rc (want $want), '$got' (want '$out')"; fails=$((fails + 1))
  else echo "ok $name"; fi
}
check full 0 "1.333333e+00 1.000000e+00 1.000000e+00" "$compare" --series "$work/a.csv" --against "$work/b.csv"
check window 0 "7.500000e-01 7.071068e-01 5.000000e-01" "$compare" --series "$work/a.csv" --against "$work/b.csv" --tmax 1
check femdiff 0 "7.500000e-01 7.071068e-01 5.000000e-01" env SPH_COMPARE="$compare" "$femdiff" --tmax 1 "$work/a.csv" "$work/b.csv"
check other_times 2 "" "$compare" --series "$work/a.csv" --against "$work/c.csv"
check no_against 2 "" "$compare" --series "$work/a.csv"
check bad_tmax 2 "" "$compare" --series "$work/a.csv" --against "$work/b.csv" --tmax x

# femdiff --lag: u_B = (cos t, sin t) at t = 0, 0.05, ..., 1 and u_A(t) = u_B(t + 1e-3). The shift is
# sin(s) / c with c = sin(dt) / dt (central differences on the circle), 1e-3 (1 + 4.2e-4); the residual is
# the part of du along the acceleration, 1 - cos s = 5e-7. So every line: |shift - 1e-3| <= 1e-6 and
# residual <= 1e-6; 19 lines (the first and last output have no central difference). The stress
# sxx = cos t shifted the same way: |dsigma| = |cos(t + s) - cos t| and after the shift 5e-7 at most (the
# same two errors); szz = 2e-3 in A only: not a lag, |dsigma| = 2e-3 is left after the shift (both to 1e-8:
# the 7 printed digits, 1e-9, and the shifted sxx, 6e-11 in the root).
circle() { awk -v s="$1" -v h=$h 'BEGIN { print h; for (k = 0; k <= 20; k++) { t = 0.05 * k
  printf "%.17g,%.17g,%.17g,%.17g,0,0,%s,0,0,0,0,0\n", t, cos(t + s), sin(t + s), cos(t + s), (s > 0 ? 2e-3 : 0) } }'; }
circle 1e-3 >"$work/lag_a.csv"; circle 0 >"$work/lag_b.csv"
got=$("$femdiff" --lag "$work/lag_a.csv" "$work/lag_b.csv" 2>&1 | awk '
  NF != 7 { print "line " NR ": " $0; bad = 1; exit }
  {
    d = $3 - 1e-3; if (d < 0) d = -d
    if (d > 1e-6 || $4 > 1e-6) { print "t = " $1 ": shift " $3 ", residual " $4; bad = 1; exit }
    c = cos($1 + 1e-3) - cos($1); want = sqrt(c * c + 4e-6); d = $6 - want; if (d < 0) d = -d
    r = $7 - 2e-3; if (r < 0) r = -r
    if (d > 1e-8 || r > 1e-8) {
      print "t = " $1 ": |dsigma| " $6 " (want " want "), after the shift " $7; bad = 1; exit
    }
    n++
  }
  END { if (!bad && n != 19) print n " lines, not 19" }')
if [ -n "$got" ]; then echo "FAIL lag: $got"; fails=$((fails + 1)); else echo "ok lag"; fi
check lag_other_times 1 "" "$femdiff" --lag "$work/a.csv" "$work/c.csv"
check lag_not_series 1 "" "$femdiff" --lag "$work/lag_a.csv" /dev/null
sed '5s/^\([^,]*\),[^,]*,/\1,0.9x,/' "$work/lag_b.csv" >"$work/lag_bad.csv"
check lag_not_a_number 1 "" "$femdiff" --lag "$work/lag_a.csv" "$work/lag_bad.csv"
[ $fails -eq 0 ]
