# Helpers of the nightly-history tests (test-nightly-*.sh), sourced by them.
#   nightly_setup VALIDATE_DIR WORK_BASE [GNUPLOT]: sets V (the scripts), W (a fresh temporary
#       directory under WORK_BASE, removed when the test passes) and GNUPLOT.
#   make_nightly DIR DATE COMMIT: DIR/meta.txt, and DIR/rows.csv from stdin (the header added).
#   run CMD...: runs CMD with stdout and stderr in $W/out, its exit status in $rc.
#   expect_rc N WHAT, expect_grep REGEX WHAT, expect_nogrep REGEX WHAT, expect_count REGEX N WHAT.
#   nightly_done: the verdict; $W is removed when every check passed (unless KEEP=1).
set -euo pipefail

nfail=0
nok=0
nightly_setup() {
  V=$1
  mkdir -p "$2"
  W=$(mktemp -d "$2/run.XXXXXX")
  GNUPLOT=${3:-gnuplot}
  command -v jq >/dev/null || { echo "FAIL: jq is required (Debian package jq)"; exit 1; }
}
ok() { nok=$((nok + 1)); echo "ok - $*"; }
bad() { nfail=$((nfail + 1)); echo "FAIL - $*"; echo "---- output:"; cat "$W/out" 2>/dev/null || true; echo "----"; }
make_nightly() {
  mkdir -p "$1"
  printf 'date: %s\ncommit: %s\ncommit_short: %s\nhost: test\n' "$2" "$3" "${3:0:7}" >"$1/meta.txt"
  { echo "case,resolution,variant,metric,value"; cat; } >"$1/rows.csv"
}
run() { set +e; "$@" >"$W/out" 2>&1; rc=$?; set -e; }
expect_rc() { if [ "$rc" -eq "$1" ]; then ok "$2 (exit $rc)"; else bad "$2: exit $rc, expected $1"; fi; }
expect_grep() { if grep -Eq -- "$1" "$W/out"; then ok "$2"; else bad "$2: no line matches /$1/"; fi; }
expect_nogrep() { if grep -Eq -- "$1" "$W/out"; then bad "$2: a line matches /$1/"; else ok "$2"; fi; }
expect_count() {
  local n
  n=$(grep -Ec -- "$1" "$W/out" || true)
  if [ "$n" -eq "$2" ]; then ok "$3"; else bad "$3: $n lines match /$1/, expected $2"; fi
}
nightly_done() {
  echo "$nok passed, $nfail failed"
  if [ "$nfail" -eq 0 ] && [ -z "${KEEP:-}" ]; then rm -rf "$W"; exit 0; fi
  echo "inputs kept in $W"
  exit 1
}
