#!/usr/bin/env bash
# validate/sph-trend: a PNG, a PDF and a data file per metric; one data block per (case,
# resolution, variant) with one row per run; a single run still gives a plot; nan values are
# left out; a value <= 0 switches to a linear axis; a metric the history lacks is reported;
# a malformed history exits 2 naming the file. gnuplot is required.
#   test-nightly-trend.sh VALIDATE_DIR WORK_BASE GNUPLOT
set -euo pipefail
. "$(dirname -- "$0")/nightly-test-lib.sh"
nightly_setup "$@"
command -v "$GNUPLOT" >/dev/null || { echo "FAIL: gnuplot ($GNUPLOT) is required (Debian package gnuplot-nox)"; exit 1; }

is_png() { [ "$(head -c 4 "$1" | od -An -tx1 | tr -d ' ')" = 89504e47 ]; }
is_pdf() { [ "$(head -c 4 "$1")" = "%PDF" ]; }
plots_ok() { # DIR METRIC...: a non-empty .dat, .png and .pdf per metric
  local d=$1 m
  shift
  for m in "$@"; do
    [ -s "$d/trend-$m.dat" ] && [ -s "$d/trend-$m.png" ] && [ -s "$d/trend-$m.pdf" ] &&
      is_png "$d/trend-$m.png" && is_pdf "$d/trend-$m.pdf" || return 1
  done
}
blocks() { grep -c '^"' "$1"; }
points() { grep -c '^[0-9]' "$1"; }

# one run
H1=$W/h1.csv
{ echo "date,commit,case,resolution,variant,metric,value"
  echo "2026-12-13T06:55:00Z,1111111000000000000000000000000000000000,swing,441,corrected,e_u,1.0000000000e-02"
  echo "2026-12-13T06:55:00Z,1111111000000000000000000000000000000000,swing,441,corrected,eu_l2,2.0000000000e-03"
} >"$H1"
run "$V/sph-trend" --history "$H1" --out "$W/one" --gnuplot "$GNUPLOT" --metrics "e_u eu_l2"
expect_rc 0 "one run"
if plots_ok "$W/one" e_u eu_l2; then ok "one run: a PNG, a PDF and a .dat per metric"; else bad "one run: plots missing"; ls -l "$W/one"; fi
if [ "$(points "$W/one/trend-e_u.dat")" -eq 1 ]; then ok "one run: a single point"; else bad "one run: $(points "$W/one/trend-e_u.dat") points"; fi
expect_nogrep '^gnuplot' "gnuplot says nothing"

# four runs (file order is not date order), two resolutions, two variants, a nan, slope values
H=$W/history.csv
{ echo "date,commit,case,resolution,variant,metric,value"
  i=0
  for d in 2026-12-14 2026-12-11 2026-12-13 2026-12-12; do
    i=$((i + 1))
    c=${i}${i}${i}${i}${i}${i}${i}000000000000000000000000000000000
    for r in 441 1681; do
      for v in corrected "fem m=20 newmark"; do
        echo "${d}T06:55:00Z,$c,swing,$r,$v,e_u,$i.0000000000e-03"
        echo "${d}T06:55:00Z,$c,swing,$r,$v,wall_s,1.$i"
      done
    done
    echo "${d}T06:55:00Z,$c,mms,1681,corrected,slope_eu_l2,$([ $i = 3 ] && echo nan || echo 2.0$i)"
    echo "${d}T06:55:00Z,$c,mms,1681,corrected,balance,$([ $i = 2 ] && echo 0 || echo 1e-9)"
  done
} >"$H"
run "$V/sph-trend" --history "$H" --out "$W/four" --gnuplot "$GNUPLOT"
expect_rc 0 "four runs, the default metrics"
if plots_ok "$W/four" e_u slope_eu_l2 balance; then ok "four runs: a PNG, a PDF and a .dat per headline metric"; else bad "four runs: plots missing"; ls -l "$W/four"; fi
if [ ! -e "$W/four/trend-wall_s.png" ]; then ok "wall_s is not a headline metric"; else bad "wall_s plotted by default"; fi
f=$W/four/trend-e_u.dat
if [ "$(blocks "$f")" -eq 4 ] && [ "$(points "$f")" -eq 16 ]; then ok "e_u: 4 blocks (resolution x variant) of 4 runs"; else bad "e_u: $(blocks "$f") blocks, $(points "$f") points"; fi
if [ "$(grep -A1 '^"swing N=441 corrected"' "$f" | tail -1)" = "0 2.0000000000e-03 2026-12-11T06:55:00Z 2222222" ]; then
  ok "runs numbered in date order, labelled with date and short commit"; else bad "first row: $(grep -A1 '^"swing N=441 corrected"' "$f" | tail -1)"; fi
f=$W/four/trend-slope_eu_l2.dat
if [ "$(points "$f")" -eq 3 ] && grep -q '^# run 2 (3333333): nan' "$f"; then ok "the nan is left out and named"; else bad "slope: $(points "$f") points"; fi
run "$V/sph-trend" --history "$H" --out "$W/four" --gnuplot "$GNUPLOT" --metrics "wall_s nosuch"
expect_rc 0 "--metrics with one unknown metric"
expect_grep 'no rows of metric nosuch' "the unknown metric is reported"
if plots_ok "$W/four" wall_s; then ok "a metric named in --metrics is plotted"; else bad "wall_s not plotted"; fi

echo "2026-12-15T06:55:00Z,abc,swing" >>"$H"
run "$V/sph-trend" --history "$H" --out "$W/bad" --gnuplot "$GNUPLOT"
expect_rc 2 "a malformed history"
expect_grep 'history\.csv line 42' "the message names the history file and the line"
nightly_done
