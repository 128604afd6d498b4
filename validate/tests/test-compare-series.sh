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
[ $fails -eq 0 ]
