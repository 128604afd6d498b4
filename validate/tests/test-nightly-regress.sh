#!/usr/bin/env bash
# validate/sph-regress against a hand-written baseline: identical values pass; a 5 % worse e_u
# fails with exactly one REGRESSION line naming case, resolution, variant, metric and +5.0 %; a
# worse order (slope) fails; changes within the tolerance pass; a missing entry fails (MISSING);
# nan fails; wall_ metrics are ignored; an improvement is listed (IMPROVED) and passes; "since"
# names the first commit of the unbroken violating run of the history; malformed inputs exit 2
# naming the file.
#   test-nightly-regress.sh VALIDATE_DIR WORK_BASE
set -euo pipefail
. "$(dirname -- "$0")/nightly-test-lib.sh"
nightly_setup "$@"
cb=bbbbbbb000000000000000000000000000000000
c1=1111111000000000000000000000000000000000
c2=2222222000000000000000000000000000000000
c3=3333333000000000000000000000000000000000
c4=4444444000000000000000000000000000000000
B=$W/baseline.json
cat >"$B" <<EOF
{
  "format": 1,
  "created": "2026-12-10T00:00:00Z",
  "commit": "$cb",
  "entries": [
    {"case": "mms", "resolution": 1681, "variant": "corrected", "metric": "e_u", "value": 1.0e-2,
     "better": "lower", "tol_rel": 0.02, "tol_abs": 0, "commit": "$cb"},
    {"case": "mms", "resolution": 1681, "variant": "corrected", "metric": "slope_eu_l2", "value": 2.0,
     "better": "higher", "tol_rel": 0, "tol_abs": 0.05, "commit": "$cb"},
    {"case": "swing", "resolution": 441, "variant": "fem m=20 newmark", "metric": "drift", "value": 1.0e-3,
     "better": "lower", "tol_rel": 0.1, "tol_abs": 1e-9, "commit": "$cb"},
    {"case": "swing", "resolution": 441, "variant": "corrected", "metric": "e_sigma", "value": 5.0e-2,
     "better": "lower", "tol_rel": 0.02, "tol_abs": 0, "commit": "$cb"},
    {"case": "swing", "resolution": 441, "variant": "corrected", "metric": "wall_s", "value": 10,
     "better": "lower", "tol_rel": 0, "tol_abs": 0, "commit": "$cb"}
  ]
}
EOF
H=$W/history.csv
echo "date,commit,case,resolution,variant,metric,value" >"$H"

# nightly NAME E_U SLOPE [no-e_sigma]: a nightly on 2026-12-14 at commit c4
nightly() {
  make_nightly "$W/$1" 2026-12-14T06:55:00Z $c4 <<EOF
mms,1681,corrected,e_u,$2
mms,1681,corrected,slope_eu_l2,$3
swing,441,fem m=20 newmark,drift,1.0000000000e-03
swing,441,corrected,wall_s,1.0000000000e+03
EOF
  [ "${4:-}" = no-e_sigma ] || echo "swing,441,corrected,e_sigma,5.0000000000e-02" >>"$W/$1/rows.csv"
}
regress() { run "$V/sph-regress" --nightly "$W/$1" --baseline "$B" --history "${2:-$H}"; }

nightly same 1.0000000000e-02 2.0000000000e+00
regress same
expect_rc 0 "identical values pass"
expect_grep '^regress: 4 checked, 0 regressions, 0 missing, 0 improved$' "summary: 4 checked (the wall_ entry not), nothing found"
expect_nogrep '^(REGRESSION|MISSING|IMPROVED)' "no finding"
expect_grep 'wall_s is ignored' "the baseline's wall_ entry is ignored (wall_s is 100 times its baseline)"

nightly worse 1.0500000000e-02 2.0000000000e+00
regress worse
expect_rc 1 "5 % worse e_u fails"
expect_count '^REGRESSION' 1 "exactly one REGRESSION line"
expect_grep '^REGRESSION mms N=1681 corrected e_u: 1\.000e-02 -> 1\.050e-02 \(\+5\.0 %, tolerance 2 % \+ 0\) since commit 4444444 \(2026-12-14\); baseline from bbbbbbb$' \
  "the line names case, resolution, variant, metric, values, +5.0 %, tolerance, since (the nightly itself: empty history) and the baseline's commit"
expect_grep '^regress: 4 checked, 1 regressions, 0 missing, 0 improved$' "summary counts 1 regression"

nightly slope 1.0000000000e-02 1.9000000000e+00
regress slope
expect_rc 1 "a worse order fails"
expect_count '^REGRESSION mms N=1681 corrected slope_eu_l2: 2\.000e\+00 -> 1\.900e\+00 \(-5\.0 %, tolerance 0 % \+ 0\.05\)' 1 \
  "one REGRESSION line for slope_eu_l2"

nightly within 1.0100000000e-02 1.9600000000e+00
regress within
expect_rc 0 "within the tolerance passes (e_u +1 %, slope -0.04)"
expect_nogrep '^(REGRESSION|IMPROVED)' "no finding within the tolerance"

nightly missing 1.0000000000e-02 2.0000000000e+00 no-e_sigma
regress missing
expect_rc 1 "a missing entry fails"
expect_count '^MISSING swing N=441 corrected e_sigma: .*missing/rows\.csv' 1 "one MISSING line naming the entry and the nightly's rows.csv"
expect_grep '^regress: 4 checked, 0 regressions, 1 missing, 0 improved$' "summary counts 1 missing"

nightly nan nan 2.0000000000e+00
regress nan
expect_rc 1 "nan fails"
expect_count '^REGRESSION mms N=1681 corrected e_u: 1\.000e-02 -> nan \(not a number' 1 "one REGRESSION line for the nan"

nightly improved 9.0000000000e-03 2.2000000000e+00
regress improved
expect_rc 0 "improvements pass"
expect_count '^IMPROVED' 2 "two IMPROVED lines (e_u -10 %, slope +0.2)"
expect_grep 'make baseline-update' "suggests make baseline-update"
expect_grep '^regress: 4 checked, 0 regressions, 0 missing, 2 improved$' "summary counts 2 improved"

# "since": history good (c1), bad (c2), bad (c3), bad (c4 = the nightly), in shuffled file order
row() { echo "$1,$2,mms,1681,corrected,e_u,$3"; }
{ echo "date,commit,case,resolution,variant,metric,value"
  row 2026-12-13T06:55:00Z $c3 1.0600000000e-02
  row 2026-12-11T06:55:00Z $c1 1.0000000000e-02
  row 2026-12-14T06:55:00Z $c4 1.0500000000e-02
  row 2026-12-12T06:55:00Z $c2 1.0400000000e-02
  row 2026-12-15T06:55:00Z 5555555000000000000000000000000000000000 1.0000000000e-02
} >"$W/h4.csv"
regress worse "$W/h4.csv"
expect_rc 1 "regression with a 4-row history"
expect_count '^REGRESSION mms N=1681 corrected e_u: .* since commit 2222222 \(2026-12-12\); baseline from bbbbbbb$' 1 \
  "since: the first bad commit of good, bad, bad, bad (a later good row ignored)"

{ echo "date,commit,case,resolution,variant,metric,value"
  row 2026-12-11T06:55:00Z $c1 1.0500000000e-02
  row 2026-12-12T06:55:00Z $c2 1.0100000000e-02
  row 2026-12-13T06:55:00Z $c3 nan
} >"$W/h3.csv"
regress worse "$W/h3.csv"
expect_count 'since commit 3333333 \(2026-12-13\)' 1 "since: bad, good, bad(nan), nightly bad -> the run after the good row"

{ echo "date,commit,case,resolution,variant,metric,value"
  row 2026-12-12T06:55:00Z $c2 1.0000000000e-02
} >"$W/h1.csv"
regress worse "$W/h1.csv"
expect_count 'since commit 4444444 \(2026-12-14\)' 1 "since: the nightly's own commit when the row before is good"

regress worse "$W/no-such-history.csv"
expect_rc 1 "a history file that does not exist counts as empty"
expect_grep 'does not exist' "and says so"

# malformed inputs: exit 2 naming the file
printf '{"format": 1, "entries": [\n' >"$W/broken.json"
run "$V/sph-regress" --nightly "$W/same" --baseline "$W/broken.json" --history "$H"
expect_rc 2 "malformed JSON"
expect_grep 'broken\.json: not valid JSON' "the message names the baseline file"

jq '.entries[0].better = "up"' "$B" >"$W/wrong.json"
run "$V/sph-regress" --nightly "$W/same" --baseline "$W/wrong.json" --history "$H"
expect_rc 2 "an entry with better = up"
expect_grep 'wrong\.json: entry 1: "better" must be' "the message names the file and the entry"

nightly brokenrows 1.0000000000e-02 2.0000000000e+00
echo "mms,1681,corrected,e_u,1.0e-02" >>"$W/brokenrows/rows.csv"
run "$V/sph-regress" --nightly "$W/brokenrows" --baseline "$B" --history "$H"
expect_rc 2 "a duplicated row in rows.csv"
expect_grep 'brokenrows/rows\.csv line 7: a second row' "the message names rows.csv and the line"

echo "2026-12-13,abc,mms" >>"$H"
run "$V/sph-regress" --nightly "$W/same" --baseline "$B" --history "$H"
expect_rc 2 "a malformed history"
expect_grep 'history\.csv line 2' "the message names the history file and the line"
nightly_done
