#!/usr/bin/env bash
# test-variants-accepted.sh SUITES_TESTS SPHSOLID: every run of the variants study that sph_suites wrote
# (the sphvar_ tests of SUITES_TESTS) is a combination of keys sphsolid accepts: `sphsolid check` with the
# run's case and keys (--kernel K as sph.kernel = K; the resolution does not enter) exits 0. A variant the
# solver refuses would fail the paper suite as a missing comparison, not as a breakdown of the method.
set -u
suites=$1 sph=$2
[ -s "$suites" ] || { echo "no generated suites at $suites"; exit 1; }
n=0 fails=0
while IFS= read -r line; do
  args=$(sed -E 's/.*"run" //; s/\)$//' <<<"$line")
  eval "argv=($args)"
  check=(check)
  for ((i = 0; i < ${#argv[@]}; i++)); do
    case ${argv[i]} in
      --particles) i=$((i + 1)) ;;
      --kernel) check+=(--set "sph.kernel=${argv[i + 1]}"); i=$((i + 1)) ;;
      *) check+=("${argv[i]}") ;;
    esac
  done
  n=$((n + 1))
  if ! err=$("$sph" "${check[@]}" 2>&1 >/dev/null); then
    fails=$((fails + 1))
    echo "FAIL: ${check[*]}: $err"
  fi
done < <(grep -E '^add_test\(\[=\[sphvar_' "$suites")
echo "$n variant runs, $fails refused"
[ "$n" -gt 0 ] && [ "$fails" -eq 0 ]
