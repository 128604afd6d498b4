#!/usr/bin/env bash
# test-html.sh VALIDATE_DIR SPH_COMPARE SPH_REPORT GNUPLOT WORKDIR SOURCE [BROWSER]
# The report's web pages, built the way make validate and make nightly build them: a synthetic case
# and gold, an "SPH" run and another code's run graded (sph-grade), validate/sph-report (sph_report and
# gnuplot) on their manifest, then validate/sph-collect nightly on a build tree holding those rows (the
# history, the trend plots, reports/nightly/index.html). Checks: both pages well formed and valid
# (xmllint, tidy), every src and href a file (validate/sph-html-check); the headline table of the case
# with both codes and their verdicts, every case in the header, a hostile message escaped, paths relative
# to the repository, the field plots drawn. With BROWSER (the nightly label): both pages loaded in it, a screenshot beside each,
# every image decoded.
set -u
V=$1 compare=$2 report=$3 gnuplot=$4 work=$5 source=$6 browser=${7:-}
export SPH_COMPARE=$compare
rm -rf "$work"; mkdir -p "$work/build/validate/runs/synth" "$work/repo/reports"
. "$(dirname "$0")/grade-test-lib.sh"
synth_case "$work/repo"
synth_gold "$work/repo"
runs=$work/build/validate/runs/synth
{ printf '# code: sphsolid\n# particles: 441\n'; series 1.02 0.0005 0; } >"$runs/sph-441-corrected.csv"
# field files (3 x 3 points at t = 0, 1; the run's ux off by 0.1 X t): the field plots and a map at t = 1
printf '[fields]\nnx = 3\nny = 3\nmaps = 1\n' >>"$work/repo/cases/synth.ini"
fields() { # A: the run's ux - the gold's = A X t
  awk -v a="$1" 'BEGIN { print "# fields_grid: 3 x 3"; print "t,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz"
    for (t = 0; t <= 1; t++) for (j = 0; j < 3; j++) for (i = 0; i < 3; i++)
      printf "%g,%g,%g,%.17g,%g,0,0,%g,0,0,0\n", t, i / 2, j / 2, t * (i / 2 + a * i / 2), j / 2 * t, 1 + t }'
}
fields 0 >"$work/repo/reference/gold/synth.fields.csv"
fields 0.1 >"$runs/sph-441-corrected.fields.csv"
{ printf '# code: othercode 2.1\n# particles: 441\n'; series 1.2 0.0001 0; } >"$work/othercode.csv"
"$V/sph-grade" "$work/repo/cases/synth.ini" "$runs/sph-441-corrected.csv" --name corrected \
  -o "$runs/cmp-441-corrected.rows.csv" >/dev/null 2>&1 || bad grade_sph "sph-grade failed"
"$V/sph-grade" "$work/repo/cases/synth.ini" "$work/othercode.csv" -o "$runs/grade-othercode.rows.csv" >/dev/null 2>&1 ||
  bad grade_other "sph-grade failed"
ini=$work/repo/cases/synth.ini gold=$work/repo/reference/gold/synth.csv
printf 'case\tsynth\t%s\ngold\tsynth\t%s\nsph\tsynth\t441\tcorrected\t%s\nrows\tsynth\t441\tcorrected\t%s\n' \
  "$ini" "$gold" "$runs/sph-441-corrected.csv" "$runs/cmp-441-corrected.rows.csv" >"$work/manifest.tsv"
printf 'graded\tsynth\t-\tothercode\t%s\nrows\tsynth\t-\tothercode\t%s\n' "$work/othercode.csv" \
  "$runs/grade-othercode.rows.csv" >>"$work/manifest.tsv"
# a run that states no particle count: graded with the generic thresholds, its line without a resolution
{ printf '# code: nocount\n'; series 1.01 0 0; } >"$work/nocount.csv"
"$V/sph-grade" "$work/repo/cases/synth.ini" "$work/nocount.csv" -o "$runs/grade-nocount.rows.csv" >/dev/null 2>&1 ||
  bad grade_nocount "sph-grade failed"
printf 'graded\tsynth\t-\tnocount\t%s\nrows\tsynth\t-\tnocount\t%s\n' "$work/nocount.csv" \
  "$runs/grade-nocount.rows.csv" >>"$work/manifest.tsv"
# a failed comparison whose message has markup in it: text on the page, never a tag
printf 'rows\tsynth\t1681\tcorrected\t%s\n' "$runs/cmp-1681-corrected.rows.csv" >>"$work/manifest.tsv"
printf '%s\n' 'sph_compare: <img src="x.png"> & "quotes" '"'"'too'"'" >"$runs/cmp-1681-corrected.rows.csv.error"
git -C "$work/repo" init -q && git -C "$work/repo" -c user.name=t -c user.email=t@t commit -q --allow-empty -m t
"$V/sph-report" --manifest "$work/manifest.tsv" --reports "$work/repo/reports" --source "$work/repo" --exe "$report" \
  --gnuplot "$gnuplot" --plots "$V/plots" >"$work/report.out" 2>&1
rc=$?
[ $rc -eq 3 ] && ok report_exit || bad report_exit "exit $rc (want 3: a comparison is missing): $(tail -3 "$work/report.out")"
out=$work/repo/reports/latest
page=$out/index.html
[ -f "$page" ] || { bad page "no $page"; exit 1; }
# the headline of synth: both codes, their e_u and verdicts (ux scaled by 1.02 and 1.2: e_u = 0.02 and 0.2
# of max|ux|/max|u| = 1 at t = 1.25, threshold e_u.441 = 0.06)
grep -Eq '^\| 441 \| corrected \| 0\.0[12][0-9]* \(0\.06\) \| PASS \|' "$out/summary.md" &&
  grep -Eq '^\| 441 \| othercode \| 0\.(19|2)[0-9]* \(0\.06\) \| FAIL \|' "$out/summary.md" && ok headline_md ||
  bad headline_md "$(grep '^| 441 |' "$out/summary.md")"
grep -q '^| - | nocount | ' "$out/summary.md" && grep -q '<tr><td class="n">-</td><td>nocount</td>' "$page" &&
  ok headline_no_count || bad headline_no_count "$(grep nocount "$out/summary.md")"
grep -Eq '<td>othercode</td><td class="n">0\.(19|2)[0-9]*</td><td class="n">0.06</td><td class="FAIL">FAIL</td>' "$page" &&
  grep -Eq '<td>corrected</td><td class="n">0\.0[12][0-9]*</td><td class="n">0.06</td><td class="PASS">PASS</td>' "$page" &&
  ok headline_html || bad headline_html "$(grep -c 'class="FAIL"' "$page") FAIL cells"
grep -q '^Cases: synth\. ' "$out/summary.md" && grep -q '<p>Cases: synth\. ' "$page" && ok case_list || bad case_list "header"
grep -qF -- '- Gold reference of `synth`: `reference/gold/synth.csv`' "$out/summary.md" && ok relative_paths ||
  bad relative_paths "$(grep 'Gold reference' "$out/summary.md")"
grep -qF '&lt;img src=&quot;x.png&quot;&gt; &amp; &quot;quotes&quot; &#39;too&#39;' "$page" && ok escaped ||
  bad escaped "$(grep -F 'SPH run failed' "$page")"
grep -q 'src="synth-corner.png"' "$page" && grep -q 'href="summary.csv"' "$page" && grep -q 'href="metrics.json"' "$page" &&
  ok plots_and_links || bad plots_and_links "$(grep -o 'src="[^"]*"' "$page" | tr '\n' ' ')"
grep -q "title2='othercode (graded)'" "$out/plots.list" && ok graded_plotted || bad graded_plotted "$(head -1 "$out/plots.list")"
for p in synth-fields synth-map-441-corrected-t1; do
  grep -q "src=\"$p.png\"" "$page" && [ -s "$out/$p.png" ] && [ -s "$out/$p.pdf" ] && ! grep -q "gnuplot failed on $p" "$work/report.out" &&
    ok "plot_$p" || bad "plot_$p" "$(grep "$p" "$work/report.out")"
done

# the nightly: sph-collect on a build tree with the rows above, its sph_report, and the report just written
ln -s "$report" "$work/build/validate/sph_report"
(cd "$work/repo" && "$V/sph-collect" nightly --build "$work/build" --reports reports --source .) >"$work/collect.out" 2>&1
rc=$?
[ $rc -eq 0 ] && ok collect_exit || bad collect_exit "exit $rc: $(tail -3 "$work/collect.out")"
nightly=$work/repo/reports/nightly/index.html
grep -q '<td class="n PASS">' "$nightly" 2>/dev/null && grep -q 'href="../history.csv"' "$nightly" &&
  grep -q '/trends/trend-e_u.png"' "$nightly" && grep -q '/report/index.html"' "$nightly" && ok nightly_page ||
  bad nightly_page "$(cat "$work/collect.out")"

check=("$V/sph-html-check" "$page" "$nightly")
[ -n "$browser" ] && check+=(--browser "$browser")
"${check[@]}" && ok html_check || bad html_check "see above"
if [ -n "$browser" ]; then
  for s in "$out/index-screenshot.png" "$work/repo/reports/nightly/index-screenshot.png"; do
    [ "$(head -c 4 "$s" 2>/dev/null | od -An -tx1 | tr -d ' ')" = 89504e47 ] && ok "screenshot $(basename "$(dirname "$s")")" ||
      bad screenshot "$s is not a PNG"
  done
fi
# the checker fails on a missing image, a link out of the report and markup that is not well formed
sed 's#src="synth-corner.png"#src="synth-nothere.png"#' "$page" >"$out/broken.html"
sed 's#href="summary.csv"#href="/etc/passwd"#' "$page" >"$out/absolute.html"
sed 's#<h1>#<h1><b>#' "$page" >"$out/unclosed.html"
for b in broken absolute unclosed; do
  if "$V/sph-html-check" "$out/$b.html" >"$work/$b.out" 2>&1; then bad "check_$b" "passed"; else ok "check_$b"; fi
done
grep -q 'synth-nothere.png.*is not a file' "$work/broken.out" && grep -q 'not a relative path' "$work/absolute.out" &&
  grep -q 'not well formed' "$work/unclosed.out" && ok check_messages || bad check_messages "$(cat "$work"/{broken,absolute,unclosed}.out)"
rm -f "$out"/{broken,absolute,unclosed}.html
[ $fails -eq 0 ]
