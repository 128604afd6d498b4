#!/usr/bin/env bash
# validate/sph-history: creates the history with its header, appends one row per nightly row,
# never appends the same nightly (commit + date) twice, appends a second nightly, refuses
# malformed input (exit 2, naming the file) without touching the history, leaves no temporary file.
#   test-nightly-history.sh VALIDATE_DIR WORK_BASE
set -euo pipefail
. "$(dirname -- "$0")/nightly-test-lib.sh"
nightly_setup "$@"
c1=1111111aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa
c2=2222222bbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbb
make_nightly "$W/n1" 2026-12-13T06:55:00Z $c1 <<'EOF'
mms,1681,corrected,eu_l2,1.2340000000e-03
mms,1681,corrected,slope_eu_l2,2.0100000000e+00
swing,441,fem m=20 newmark,e_u,nan
swing,441,corrected/rate/adjoint,wall_s,1.5000000000e+01
EOF
make_nightly "$W/n2" 2026-12-14T06:55:00Z $c2 <<'EOF'
mms,1681,corrected,eu_l2,1.3000000000e-03
swing,441,corrected/rate/adjoint,wall_s,1.6000000000e+01
EOF
H=$W/reports/history.csv

run "$V/sph-history" --nightly "$W/n1" --history "$H"
expect_rc 0 "first append"
expect_grep 'appended 4 rows .*created' "says it created the history and appended 4 rows"
if [ "$(head -1 "$H")" = "date,commit,case,resolution,variant,metric,value" ]; then ok "header"; else bad "header: $(head -1 "$H")"; fi
if [ "$(wc -l <"$H")" -eq 5 ]; then ok "header + 4 rows"; else bad "$(wc -l <"$H") lines, expected 5"; fi
if grep -qxF "2026-12-13T06:55:00Z,$c1,swing,441,fem m=20 newmark,e_u,nan" "$H"; then
  ok "a row carries date and commit from meta.txt, the variant with spaces, the nan"
else bad "row with date, commit and nan not found"; fi

cp "$H" "$W/before"
run "$V/sph-history" --nightly "$W/n1" --history "$H"
expect_rc 0 "the same nightly again"
expect_grep 'already in .*nothing appended' "says the nightly is already in the history"
if cmp -s "$H" "$W/before"; then ok "no duplicated rows"; else bad "the history changed"; fi

run "$V/sph-history" --nightly "$W/n2" --history "$H"
expect_rc 0 "second nightly"
if [ "$(wc -l <"$H")" -eq 7 ] && [ "$(grep -c "^2026-12-14T06:55:00Z,$c2," "$H")" -eq 2 ]; then
  ok "second nightly appended (7 lines)"
else bad "after the second nightly: $(wc -l <"$H") lines"; fi
if [ "$(grep -c '^date,' "$H")" -eq 1 ]; then ok "one header only"; else bad "header repeated"; fi

cp "$H" "$W/before"
make_nightly "$W/n3" 2026-12-15T06:55:00Z 3333333ccccccccccccccccccccccccccccccccc <<'EOF'
mms,1681,corrected,eu_l2,1.3000000000e-03
mms,1681,corrected,eu_l2
EOF
run "$V/sph-history" --nightly "$W/n3" --history "$H"
expect_rc 2 "malformed rows.csv"
expect_grep "n3/rows.csv line 3" "the message names rows.csv and the line"
if cmp -s "$H" "$W/before"; then ok "the history is untouched"; else bad "the history changed"; fi

make_nightly "$W/n4" 2026-12-15T06:55:00Z 4444444 <<'EOF'
mms,1681,corrected,eu_l2,1.3000000000e-03
EOF
run "$V/sph-history" --nightly "$W/n4" --history "$H"
expect_rc 2 "meta.txt with a short commit"
expect_grep "n4/meta.txt: commit" "the message names meta.txt"

make_nightly "$W/n5" 2026-12-15T06:55:00Z 5555555ddddddddddddddddddddddddddddddddd <<'EOF'
mms,1681,corrected,eu_l2,1.3000000000e-03
EOF
printf 'date,commit,case\n' >"$W/bad-history.csv"
run "$V/sph-history" --nightly "$W/n5" --history "$W/bad-history.csv"
expect_rc 2 "a history with a wrong header"
expect_grep "bad-history.csv line 1: the header" "the message names the history file"

if ls -A "$W/reports" "$W" | grep -q '\.tmp$'; then bad "a temporary file was left"; else ok "no temporary file left"; fi
nightly_done
