#!/usr/bin/env bash
# test-grade-series.sh SPH_GRADE SPH_COMPARE CASE.ini RUN.csv GOLD.csv WINDOW PARTICLES NAME WORKDIR
# A run whose error is known graded as if from another code: validate/sph-grade's e_u, e_sigma (over
# t <= WINDOW; "none": the full run) and e_u_full, e_sigma_full, drift equal what the two-series
# comparison `sph_compare --series RUN --against GOLD` prints (the harness's distance of a FEM run from
# the gold, the "its error" of the matched-FEM column), and the rows name the case, PARTICLES and NAME.
# Tolerance 1e-6 relative: the rows file holds %.9e (5e-10 relative), --series prints %.6e (5e-7).
set -u
grade=$1 compare=$2 ini=$3 run=$4 gold=$5 window=$6 n=$7 name=$8 work=$9
export SPH_COMPARE=$compare
mkdir -p "$work"
rows=$work/$name-rows.csv
. "$(dirname "$0")/grade-test-lib.sh"
"$grade" "$ini" "$run" --name "$name" --particles "$n" --gold "$gold" -o "$rows" >"$work/$name.out" 2>&1
rc=$?; [ $rc -eq 0 ] && ok "$name exit" || bad "$name exit" "exit $rc: $(cat "$work/$name.out")"
tmax=(); [ "$window" = none ] || tmax=(--tmax "$window")
read -r wu ws wd <<<"$("$compare" --series "$run" --against "$gold" "${tmax[@]}")"
read -r fu fs fd <<<"$("$compare" --series "$run" --against "$gold")"
near "$name e_u" "$(row "$rows" e_u)" "$wu" 1e-6
near "$name e_sigma" "$(row "$rows" e_sigma)" "$ws" 1e-6
near "$name e_u_full" "$(row "$rows" e_u_full)" "$fu" 1e-6
near "$name e_sigma_full" "$(row "$rows" e_sigma_full)" "$fs" 1e-6
[ -z "$(row "$rows" drift)" ] || near "$name drift" "$(row "$rows" drift)" "$fd" 1e-6
want=$(sed -n 's/^\[case\]//; /^name *=/{s/^name *= *//; s/ *[;#].*//; p; q}' "$ini"),$n,$name
[ "$(awk -F, '!/^#/ && $4 == "e_u" { print $1 "," $2 "," $3 }' "$rows")" = "$want" ] && ok "$name rows schema" ||
  bad "$name rows schema" "$(grep ',e_u,' "$rows")"
[ $fails -eq 0 ]
