# Shared by test-grade.sh and test-grade-series.sh (sourced): results and the reading of a rows file.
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
