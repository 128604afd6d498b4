#!/usr/bin/env bash
# test-ladder.sh SPH_LADDER SPH_TABLE WORKDIR: the order check of sph-ladder on known inputs.
# Rows with e = 0.5 h^2 (SPH) and e = 2 h^3 (FEM) over three levels: the stated orders 2 and 3 pass,
# a stated 1 fails with an ORDER MISSED line naming the metric, a metric without rows fails too,
# and a level below --fit-from is left out of the check (it breaks the power law on purpose).
set -u
ladder=$1 table=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
fails=0
specs=()
for n in 121 441 1681 6561; do
  h=$(awk -v n=$n 'BEGIN { printf "%.12g", 1 / (sqrt(n) - 1) }')
  for fam in sph fem; do
    f=$work/$fam-$n.rows.csv
    echo "# comparator: test" >"$f"
    echo "case,resolution,kernel,metric,value" >>"$f"
    awk -v h="$h" -v n=$n -v fam=$fam 'BEGIN { e = (fam == "sph") ? 0.5 * h^2 : 2 * h^3; if (n == 121) e *= 10
      printf "t,%d,%s,eu_l2,%.12e\n", n, fam, e }' >>"$f"
    printf '# wall_time_s: 1.5\n' >"$work/$fam-$n.csv"
    specs+=("$([ $fam = sph ] && echo 'SPH corrected' || echo 'FEM P2 newmark')|$n|$h|$f|$work/$fam-$n.csv")
  done
done
check() { # NAME WANT_RC GREP ARGS...
  local name=$1 want=$2 pat=$3; shift 3
  out=$("$ladder" --case t --out "$work/out-$name" --table "$table" --check --fit-from 441 "$@" -- "${specs[@]}" 2>&1); rc=$?
  if [ $rc -ne "$want" ] || ! grep -q -- "$pat" <<<"$out"; then echo "FAIL $name (exit $rc, want $want, pattern '$pat'):"; echo "$out"; fails=$((fails + 1))
  else echo "ok $name"; fi
}
check stated_orders 0 "order ok: t FEM P2 newmark eu_l2 slope 3" --expected "eu_l2=2" --fem-expected "eu_l2=3"
check wrong_order 1 "ORDER MISSED: t SPH corrected eu_l2 slope 2" --expected "eu_l2=1"
check missing_metric 1 "ORDER MISSED: t SPH es_l2: no fitted slope" --expected "es_l2=2"
[ -s "$work/out-stated_orders/convergence.md" ] && grep -q "Order check" "$work/out-stated_orders/asymptotic.md" \
  && echo "ok tables written" || { echo "FAIL tables"; fails=$((fails + 1)); }
exit $((fails > 0))
