#!/usr/bin/env bash
# validate/sph-baseline: without --yes nothing is written; with --yes the baseline is written
# (default tolerances by metric name, no wall_ metric, no nan, sorted, pretty-printed); the diff
# lists added, changed (old -> new, relative change), removed and kept entries; per-entry
# tolerances of the old baseline are kept; the output does not depend on the order of the rows;
# an unchanged baseline is not rewritten; a malformed old baseline exits 2 naming the file; the
# nightly a baseline was made from passes sph-regress.
#   test-nightly-baseline.sh VALIDATE_DIR WORK_BASE
set -euo pipefail
. "$(dirname -- "$0")/nightly-test-lib.sh"
nightly_setup "$@"
c1=1111111000000000000000000000000000000000
c2=2222222000000000000000000000000000000000
B=$W/reports/baseline.json
mkdir -p "$W/reports"
make_nightly "$W/n1" 2026-12-13T06:55:00Z $c1 <<'EOF'
swing,1681,corrected,e_u,5.0000000000e-03
swing,441,corrected,e_u,1.0000000000e-02
swing,441,corrected,drift,1.0000000000e-06
swing,441,corrected,hg,3.0000000000e-02
swing,441,corrected,wall_s,1.2000000000e+01
mms,1681,corrected/rate/adjoint,slope_eu_l2,2.0000000000e+00
mms,1681,fem m=20 newmark,es_max,4.0000000000e-03
mms,441,corrected,e_sigma,nan
mms,441,corrected,steps,4.0000000000e+02
EOF

run "$V/sph-baseline" --nightly "$W/n1" --baseline "$B"
expect_rc 0 "a first baseline without --yes"
if [ -e "$B" ]; then bad "without --yes the baseline was written"; else ok "without --yes nothing is written"; fi
expect_grep 'run with --yes \(make baseline-update YES=1\)' "says how to write it"
expect_count '^added ' 6 "six entries added (not wall_s, not the nan, not steps)"
expect_grep 'steps matches no pattern' "warns about a metric without a default"

run "$V/sph-baseline" --nightly "$W/n1" --baseline "$B" --yes
expect_rc 0 "with --yes"
if [ -s "$B" ] && jq -e '.format == 1' "$B" >/dev/null; then ok "with --yes the baseline is written (format 1)"; else bad "no baseline written"; fi
if [ "$(jq '[.entries[] | select(.metric | startswith("wall_"))] | length' "$B")" = 0 ]; then ok "no wall_ entry"; else bad "a wall_ entry"; fi
if [ "$(jq -c '[.entries[] | [.case, .resolution, .variant, .metric]]' "$B")" = \
     '[["mms",1681,"corrected/rate/adjoint","slope_eu_l2"],["mms",1681,"fem m=20 newmark","es_max"],["swing",441,"corrected","drift"],["swing",441,"corrected","e_u"],["swing",441,"corrected","hg"],["swing",1681,"corrected","e_u"]]' ]
then ok "entries sorted by case, resolution (as a number), variant, metric"; else bad "order: $(jq -c '[.entries[] | .metric]' "$B")"; fi
tols=$(jq -r '.entries[] | "\(.metric) \(.better) \(.tol_rel) \(.tol_abs)"' "$B" | sort -u | tr '\n' ';')
if [ "$tols" = "drift lower 0.1 1e-09;e_u lower 0.02 0;es_max lower 0.02 0;hg lower 0.1 0;slope_eu_l2 higher 0 0.05;" ]; then
  ok "default tolerances by metric name"; else bad "tolerances: $tols"; fi
if [ "$(grep -c '"case"' "$B")" -eq 6 ]; then ok "pretty-printed (one field a line)"; else bad "not one field a line"; fi

run "$V/sph-regress" --nightly "$W/n1" --baseline "$B" --history "$W/reports/history.csv"
expect_rc 0 "the nightly the baseline was made from passes sph-regress"

cp "$B" "$W/b1"
run "$V/sph-baseline" --nightly "$W/n1" --baseline "$B" --yes
expect_grep 'up to date: not rewritten' "the same nightly again: not rewritten"
if cmp -s "$B" "$W/b1"; then ok "the file is unchanged"; else bad "the file changed"; fi

# a hand-set tolerance, then a second nightly: e_u changed, hg gone, a new resolution, drift nan
jq '(.entries[] | select(.case == "swing" and .resolution == 441 and .metric == "e_u") | .tol_rel) = 0.5' "$B" >"$W/b" && mv "$W/b" "$B"
cp "$B" "$W/b1"
make_nightly "$W/n2" 2026-12-14T06:55:00Z $c2 <<'EOF'
swing,6561,corrected,e_u,2.5000000000e-03
swing,441,corrected,drift,nan
mms,1681,fem m=20 newmark,es_max,3.0000000000e-03
swing,441,corrected,e_u,1.1000000000e-02
swing,1681,corrected,e_u,5.0000000000e-03
mms,1681,corrected/rate/adjoint,slope_eu_l2,1.9000000000e+00
swing,441,corrected,wall_s,9.9000000000e+01
EOF
run "$V/sph-baseline" --nightly "$W/n2" --baseline "$B"
expect_rc 0 "a second nightly without --yes"
if cmp -s "$B" "$W/b1"; then ok "without --yes the old baseline stays as it was"; else bad "the baseline changed without --yes"; fi
expect_count '^changed swing N=441 corrected e_u: 1\.000e-02 -> 1\.100e-02 \(\+10\.0 %\)$' 1 \
  "the diff lists the changed value with old -> new and the relative change (within the hand-set 50 %)"
expect_count '^added   swing N=6561 corrected e_u: 2\.500e-03' 1 "the diff lists the added entry"
expect_count '^removed swing N=441 corrected hg: 3\.000e-02' 1 "the diff lists the removed entry"
expect_count '^kept    swing N=441 corrected drift: 1\.000e-06 \(the nightly has nan' 1 "a nan keeps the old entry"
expect_count '^changed mms N=1681 fem m=20 newmark es_max: 4\.000e-03 -> 3\.000e-03 \(-25\.0 %, better than the tolerance 2 % \+ 0\)$' 1 \
  "a change beyond the tolerance is marked"
expect_count '^changed mms N=1681 corrected/rate/adjoint slope_eu_l2: 2\.000e\+00 -> 1\.900e\+00 \(-5\.0 %, worse than the tolerance 0 % \+ 0\.05\)$' 1 \
  "a lower order is marked worse"
expect_grep '^baseline: 1 added, 3 changed, 1 removed, 1 unchanged, 1 kept' "the counts"

run "$V/sph-baseline" --nightly "$W/n2" --baseline "$B" --yes
expect_rc 0 "the second nightly with --yes"
e=$(jq -c '.entries[] | select(.case == "swing" and .resolution == 441 and .metric == "e_u") | [.value, .tol_rel, .commit]' "$B")
if [ "$e" = "[0.011,0.5,\"$c2\"]" ]; then ok "new value, the hand-set tolerance kept, the new commit"; else bad "entry: $e"; fi
e=$(jq -r '.entries[] | select(.case == "swing" and .resolution == 1681) | .commit' "$B")
if [ "$e" = "$c1" ]; then ok "an unchanged value keeps the commit it came from"; else bad "commit $e"; fi
e=$(jq -c '.entries[] | select(.metric == "drift") | .value' "$B")
if [ "$e" = "1e-06" ]; then ok "the kept entry is in the new baseline"; else bad "drift: $e"; fi
if [ "$(jq '[.entries[] | select(.metric == "hg")] | length' "$B")" = 0 ]; then ok "the removed entry is gone"; else bad "hg still there"; fi

# the order of the rows does not matter
mkdir -p "$W/n3"
cp "$W/n2/meta.txt" "$W/n3/"
{ head -1 "$W/n2/rows.csv"; tail -n +2 "$W/n2/rows.csv" | sort -r; } >"$W/n3/rows.csv"
cp "$W/b1" "$W/b3"
"$V/sph-baseline" --nightly "$W/n3" --baseline "$W/b3" --yes >/dev/null 2>&1
if cmp -s <(jq 'del(.created, .nightly)' "$B") <(jq 'del(.created, .nightly)' "$W/b3"); then
  ok "the same rows in another order give the same baseline"; else bad "the output depends on the row order"; fi

printf '{"format": 1, "entries": [ {"case": "mms",, } ]}\n' >"$W/broken.json"
cp "$W/broken.json" "$W/b1"
run "$V/sph-baseline" --nightly "$W/n1" --baseline "$W/broken.json" --yes
expect_rc 2 "a malformed old baseline"
expect_grep 'broken\.json: not valid JSON' "the message names the file"
if cmp -s "$W/broken.json" "$W/b1"; then ok "the malformed file is left alone"; else bad "the malformed file was overwritten"; fi

echo '{"format": 2, "entries": []}' >"$W/f2.json"
run "$V/sph-baseline" --nightly "$W/n1" --baseline "$W/f2.json"
expect_rc 2 "a baseline of another format"
expect_grep 'f2\.json: "format" must be 1' "the message names the file and the key"
if ls -A "$W/reports" | grep -q '\.tmp$'; then bad "a temporary file was left"; else ok "no temporary file left"; fi
nightly_done
