#!/usr/bin/env bash
# test-grade.sh SPH_GRADE SPH_COMPARE WORKDIR [SPHSOLID SOURCE]: validate/sph-grade (sph_compare --grade) on series whose
# errors are known. A synthetic case and gold (cases/synth.ini, reference/gold/synth.csv: found from the
# case's path), a FEM-like "matched-mesh" series graded as if from another code: its e_u, e_sigma
# (window t <= 3 and full run) and drift equal what `sph_compare --series FEM --against GOLD` prints,
# the same metric code. Then a ux shift, --strict, and the error paths (exit code, message fragment).
# With SPHSOLID and SOURCE: sphsolid's own swing and mms runs at 441 particles (a second) graded with
# --grade give the rows of sph_compare's own mode (case, N, metric, value ... verdict: every field equal).
set -u
grade=$1 compare=$2 work=$3 solver=${4:-} source=${5:-}
export SPH_COMPARE=$compare
rm -rf "$work"; mkdir -p "$work/cases" "$work/reference/gold"
. "$(dirname "$0")/grade-test-lib.sh"
synth_case "$work"
synth_gold "$work"
{ printf '# code: sphsolid FEM reference (matched mesh m=10)\n# method: fem\n# case: synth\n'; series 1.03 0.002 0.05; } \
  >"$work/fem.csv"

# 1. the FEM's matched-mesh series graded as if from another code (tests/test-grade-series.sh: the rows
# equal those of the two-series comparison, over the window t <= 3 and the full run)
bash "$(dirname "$0")/test-grade-series.sh" "$grade" "$compare" "$work/cases/synth.ini" "$work/fem.csv" \
  "$work/reference/gold/synth.csv" 3 441 femish "$work/series" || fails=$((fails + 1))
cp "$work/series/femish-rows.csv" "$work/fem-rows.csv"
"$grade" "$work/cases/synth.ini" "$work/fem.csv" --name femish --particles 441 >"$work/fem.out" 2>&1
# balance: E + D - E(0) = 0 by construction (D = the energy lost): a few ulps of E(0) = 1 (1e-14)
awk -v b="$(row "$work/fem-rows.csv" balance)" 'BEGIN { exit !(b != "" && b >= 0 && b < 1e-14) }' && ok fem_balance ||
  bad fem_balance "$(row "$work/fem-rows.csv" balance)"
grep -q '^e_u  *441 ' "$work/fem.out" && grep -q 'code femish, 441 particles' "$work/fem.out" && ok fem_table ||
  bad fem_table "$(cat "$work/fem.out")"

# 2. the gold with ux + 0.01 at every t: e_u = 0.01 / max_t |u_gold| (u_gold = (sin wt, 0.5 sin 2wt)),
# max over the 101 output times computed here; 1e-8 relative: the %.9e of the rows file.
awk -F, 'BEGIN { OFS = "," } /^#/ || $1 == "t" { print; next } { $2 = sprintf("%.17g", $2 + 0.01); print }' \
  "$work/reference/gold/synth.csv" | sed 's/^# code: .*/# code: othercode 2.1/' >"$work/shift.csv"
want=$(awk 'BEGIN { w = 2 * 3.141592653589793 / 5; m = 0
  for (i = 0; i <= 100; i++) { t = i * 0.05; if (t > 3 + 1e-9) break; x = sin(w * t); y = 0.5 * sin(2 * w * t); n = sqrt(x * x + y * y); if (n > m) m = n }
  printf "%.17g", 0.01 / m }')
"$grade" "$work/cases/synth.ini" "$work/shift.csv" -o "$work/shift-rows.csv" >"$work/shift.out" 2>&1
rc=$?; [ $rc -eq 0 ] && ok shift_exit || bad shift_exit "exit $rc: $(cat "$work/shift.out")"
near shift_e_u "$(row "$work/shift-rows.csv" e_u)" "$want" 1e-8
near shift_e_sigma "$(row "$work/shift-rows.csv" e_sigma)" 0 0
# no --particles, no '# particles:': the generic thresholds (e_u has none: info), said in the table
[ "$(row_verdict "$work/shift-rows.csv" e_u)" = info ] && grep -q 'code othercode, no particle count' "$work/shift.out" &&
  ok shift_generic || bad shift_generic "$(cat "$work/shift.out")"
# '# particles: 441' in the run's header counts as --particles 441: e_u = 0.0101 + 0.001 <= 0.06
sed '1i # particles: 441' "$work/shift.csv" >"$work/shift441.csv"
"$grade" "$work/cases/synth.ini" "$work/shift441.csv" -o "$work/shift441-rows.csv" >/dev/null 2>&1
[ "$(row_verdict "$work/shift441-rows.csv" e_u)" = PASS ] && ok shift_particles_meta ||
  bad shift_particles_meta "$(row_verdict "$work/shift441-rows.csv" e_u)"

# 3. --strict: exit 1 on a FAIL row (ux + 0.2: e_u ~ 0.2 > 0.06), 0 without it
awk -F, 'BEGIN { OFS = "," } /^#/ || $1 == "t" { print; next } { $2 = sprintf("%.17g", $2 + 0.2); print }' \
  "$work/reference/gold/synth.csv" >"$work/far.csv"
"$grade" "$work/cases/synth.ini" "$work/far.csv" --particles 441 >/dev/null 2>&1; rc0=$?
"$grade" "$work/cases/synth.ini" "$work/far.csv" --particles 441 --strict >"$work/far.out" 2>&1; rc1=$?
[ $rc0 -eq 0 ] && [ $rc1 -eq 1 ] && grep -q '^e_u .* FAIL$' "$work/far.out" && ok strict || bad strict "exit $rc0, $rc1"

# 4. error paths: exit code and a fragment of the one-line message
err() { # NAME WANT_RC FRAGMENT ARGS...
  local name=$1 want=$2 frag=$3; shift 3
  msg=$("$grade" "$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -eq "$want" ] && grep -qF -- "$frag" <<<"$msg"; then ok "$name"; else bad "$name" "exit $rc (want $want): $msg"; fi
}
cut -d, -f1-4,6- "$work/fem.csv" >"$work/nosyy.csv"
err missing_column 2 "nosyy.csv:4: missing column 'syy'" "$work/cases/synth.ini" "$work/nosyy.csv"
sed '10s/^\([^,]*\),[^,]*,/\1,nan,/' "$work/fem.csv" >"$work/nan.csv"
err nan 2 "nan.csv:10: column 'ux' is NaN" "$work/cases/synth.ini" "$work/nan.csv"
sed '12{h;d};13G' "$work/fem.csv" >"$work/order.csv"
err time_order 2 "order.csv:13: t = 0.35000000000000003 does not follow t = 0.40000000000000002" \
  "$work/cases/synth.ini" "$work/order.csv"
head -64 "$work/fem.csv" >"$work/short.csv"
err short_range 2 "short.csv:64: last row is at t = 2.95, expected the end time 5" "$work/cases/synth.ini" "$work/short.csv"
err unknown_option 2 "unknown option --bogus" "$work/cases/synth.ini" "$work/fem.csv" --bogus 1
err with_kernel 2 "--grade takes" "$work/cases/synth.ini" "$work/fem.csv" --kernel corrected
err bad_particles 2 "--particles x: not a positive integer" "$work/cases/synth.ini" "$work/fem.csv" --particles x
sed '1i # particles: 44x' "$work/fem.csv" >"$work/badp.csv"
err bad_particles_meta 2 "metadata '# particles: 44x' is not a positive integer" "$work/cases/synth.ini" "$work/badp.csv"
sed '1i # particles: 441x' "$work/fem.csv" >"$work/badp2.csv"
err bad_particles_meta_given 2 "metadata '# particles: 441x' is not a positive integer" "$work/cases/synth.ini" \
  "$work/badp2.csv" --particles 441
err particles_disagree 2 "metadata says particles 441, --particles 1681" "$work/cases/synth.ini" \
  "$work/shift441.csv" --particles 1681
err unreadable_run 3 "missing.csv: cannot open" "$work/cases/synth.ini" "$work/missing.csv"
err unreadable_gold 3 "nogold.csv: cannot open the gold reference of case synth" "$work/cases/synth.ini" "$work/fem.csv" \
  --gold "$work/nogold.csv"
err unreadable_case 3 "nocase.ini" "$work/cases/nocase.ini" "$work/fem.csv"
err usage 2 "usage: sph-grade" "$work/cases/synth.ini"
# a failed comparison removes a stale output only when it is a regular file: a pipe given as -o stays
mkfifo "$work/pipe.csv"
err pipe_output 3 "missing.csv: cannot open" "$work/cases/synth.ini" "$work/missing.csv" -o "$work/pipe.csv"
if [ -p "$work/pipe.csv" ] && [ -f "$work/pipe.csv.error" ]; then ok pipe_left; else bad pipe_left "the pipe was replaced"; fi

# 5. sphsolid's own runs: the same rows through --grade as through the harness's own comparison
if [ -n "$solver" ]; then
  same() { # NAME CASE GOLD(empty: the default) RUN
    local name=$1 ini=$2 gold=$3 run=$4
    "$compare" --case "$ini" --run "$run" --gold "${gold:-$source/reference/gold/swing.csv}" --particles 441 \
      --kernel corrected -o "$work/$name-own.csv" >/dev/null 2>&1
    "$grade" "$ini" "$run" ${gold:+--gold "$gold"} -o "$work/$name-graded.csv" >/dev/null 2>&1 || { bad "$name" "grade failed"; return; }
    if [ -s "$work/$name-own.csv" ] && diff <(grep -v '^#' "$work/$name-own.csv" | cut -d, -f1,2,4-9) \
      <(grep -v '^#' "$work/$name-graded.csv" | cut -d, -f1,2,4-9) >"$work/$name.diff"; then ok "$name"
    else bad "$name" "$(head -5 "$work/$name.diff")"; fi
  }
  "$solver" run "$source/cases/swing.ini" --particles 441 --fields "$work/swing441.fields.csv" -o "$work/swing441.csv" >/dev/null 2>&1 &&
    same own_swing "$source/cases/swing.ini" "" "$work/swing441.csv" || bad own_swing "the run failed"
  "$solver" exact "$source/cases/mms.ini" -o "$work/exact.csv" >/dev/null 2>&1 &&
    "$solver" run "$source/cases/mms.ini" --particles 441 -o "$work/mms441.csv" >/dev/null 2>&1 &&
    same own_mms "$source/cases/mms.ini" "$work/exact.csv" "$work/mms441.csv" || bad own_mms "the runs failed"
fi
# 6. make validate RUNS=...: sph_suites writes a grade test per run and the report's manifest lines for
# its rows (SPH_SUITES, the program; the other paths are not run here)
if [ -n "${SPH_SUITES:-}" ]; then
  suites() { # RUNS-FILE-CONTENT -> exit status; writes $work/suites.cmake, $work/manifest.tsv, $work/suites.err
    printf '%s\n' "$1" >"$work/grade-runs.txt"
    local o=() k
    for k in solver compare variant table report run-fem validate runs cache reports binary freefem gmsh ff-version \
      ff-loadpath gnuplot; do o+=("--$k" "/x/$k"); done
    "$SPH_SUITES" "${o[@]}" --source "$work" --out "$work/suites.cmake" --manifest "$work/manifest.tsv" \
      --grade-runs "$work/grade-runs.txt" "$work/cases/synth.ini" 2>"$work/suites.err"
  }
  if suites "cases/synth.ini:shift.csv:othercode $work/cases/synth.ini:$work/fem.csv"; then ok suites_exit
  else bad suites_exit "$(cat "$work/suites.err")"; fi
  # synth has no [case] suites: its case and gold lines come with the runs, once
  [ "$(grep -c "^case	synth	$work/cases/synth.ini$" "$work/manifest.tsv")" = 1 ] &&
    grep -q "^gold	synth	$work/cases/../reference/gold/synth.csv$" "$work/manifest.tsv" &&
    grep -q "^graded	synth	-	othercode	$work/shift.csv$" "$work/manifest.tsv" &&
    grep -q "^rows	synth	-	othercode	/x/runs/synth/grade-othercode.rows.csv$" "$work/manifest.tsv" &&
    grep -q "^rows	synth	-	fem	/x/runs/synth/grade-fem.rows.csv$" "$work/manifest.tsv" && ok suites_manifest ||
    bad suites_manifest "$(cat "$work/manifest.tsv")"
  grep -q '^add_test(\[=\[grade_synth_othercode\]=\] .*"/x/validate/sph-grade" "'"$work"'/cases/synth.ini" "'"$work"'/shift.csv" "--name" "othercode" "-o" "/x/runs/synth/grade-othercode.rows.csv")$' \
    "$work/suites.cmake" && grep -q 'grade_synth_othercode\]=\] PROPERTIES .*LABELS "quick;nightly;grade"' "$work/suites.cmake" &&
    ok suites_test || bad suites_test "$(grep grade_ "$work/suites.cmake")"
  serr() { # NAME FRAGMENT RUNS
    if suites "$3"; then bad "$1" "exit 0"
    elif grep -qF -- "$2" "$work/suites.err"; then ok "$1"; else bad "$1" "$(cat "$work/suites.err")"; fi
  }
  serr suites_spec "'cases/synth.ini:shift.csv:a:b': expected CASE.ini:RUN.csv[:NAME]" "cases/synth.ini:shift.csv:a:b"
  serr suites_spec_short "expected CASE.ini:RUN.csv[:NAME]" "cases/synth.ini"
  serr suites_name "the name 'b@d' is not 1 to 31 letters" "cases/synth.ini:shift.csv:b@d"
  serr suites_run "$work/none.csv: cannot open" "cases/synth.ini:none.csv"
  serr suites_case "nocase.ini" "cases/nocase.ini:shift.csv"
fi
[ $fails -eq 0 ]
