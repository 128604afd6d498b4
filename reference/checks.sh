# Checks shared by the reference's scripts (run-fem, study, gold-two-level), sourced after $prog is
# set: one-line errors with the exit codes 1 (input), 2 (a failed run), 3 (I/O); whole numbers and
# reals checked in full before anything runs; outputs only over regular files, written as .tmp and
# synced before the rename.
die() { echo "$prog: error: $*" >&2; exit "${rc:-1}"; }
fail() { rc=2 die "$@"; }
ioerr() { rc=3 die "$@"; }
int_in() { # name value lo hi
  [[ "$2" =~ ^[0-9]{1,9}$ ]] && [ "$((10#$2))" -ge "$3" ] && [ "$((10#$2))" -le "$4" ] \
    || die "$1 $2: expected a whole number in [$3, $4]"
}
real_in() { # name value lo hi [1: lo excluded]
  local b='['
  [ "${5:-0}" = 1 ] && b='('
  [[ "$2" =~ ^[0-9]+([.][0-9]*)?([eE][-+]?[0-9]+)?$|^[.][0-9]+([eE][-+]?[0-9]+)?$ ]] \
    && awk -v x="$2" -v lo="$3" -v hi="$4" -v open="${5:-0}" 'BEGIN { exit !((open ? x > lo : x >= lo) && x <= hi) }' \
    || die "$1 $2: expected a number in $b$3, $4]"
}
out_check() { # path: absent or a regular file (not a link, a device, a directory), in a writable directory
  local f
  for f in "$1" "$1.tmp"; do
    { [ ! -L "$f" ] && { [ ! -e "$f" ] || [ -f "$f" ]; }; } || ioerr "$f exists and is not a regular file; refusing to replace it"
  done
  local d
  d=$(dirname -- "$1")
  [ -d "$d" ] && [ -w "$d" ] || ioerr "output directory $d does not exist or is not writable"
}
commit_tmp() { # path: $path.tmp, complete, becomes $path
  sync -- "$1.tmp" 2>/dev/null || true
  mv -f -- "$1.tmp" "$1" || ioerr "cannot rename $1.tmp to $1"
}
# observed order of two successive level differences (levels a factor 2 apart)
order() { awk -v a="$1" -v b="$2" 'BEGIN { if (a > 0 && b > 0) printf "%.2f", log(a/b)/log(2); else printf "-" }'; }
# estimate d_last p_prev p_last -> "est method": the error of the finest level from the last level
# difference d and the observed orders. Richardson d / (2^p - 1) when the last two orders agree within
# 25 % (p_last >= 0.3); otherwise the larger of d and d / (2^p_last - 1) for an observed 0 < p_last < 1
# (an error C h^p with p < 1 is larger than the difference that halving h makes), else d.
estimate() {
  awk -v d="$1" -v p1="$2" -v p2="$3" 'BEGIN {
    if (p1 != "" && p2 != "" && p1 != "-" && p2 != "-" && p2 >= 0.3 && (p1 - p2 <= 0.25*(p1 > p2 ? p1 : p2)) && (p2 - p1 <= 0.25*(p1 > p2 ? p1 : p2)))
      printf "%.3e richardson(p=%.2f)", d/(2^p2 - 1), p2
    else if (p2 != "" && p2 != "-" && p2 > 0 && p2 < 1)
      printf "%.3e richardson_unconfirmed(p=%s,%s_not_stable)", d/(2^p2 - 1), p1, p2
    else printf "%.3e difference(p=%s,%s_not_stable)", d, p1, p2 }'
}
# case_has_fields CASE.ini [CASE.idp]: true when the case has a [fields] sample grid (fieldNX >= 2 in
# its FreeFEM include: the given one, else "$SPHSOLID export-freefem", as run-fem makes it)
case_has_fields() {
  local idp=${2:-} tmp="" nx
  if [ -z "$idp" ]; then
    tmp=$(mktemp "${TMPDIR:-/tmp}/case-idp.XXXXXX") || ioerr "cannot create a temporary file"
    "${SPHSOLID:-$here/../build/solver/sphsolid}" export-freefem "$1" -o "$tmp" >/dev/null 2>&1 \
      || { rm -f "$tmp" "$tmp.tmp"; die "sphsolid export-freefem failed on $1"; }
    idp=$tmp
  fi
  nx=$(sed -n 's/.*\bfieldNX *= *\([0-9]*\).*/\1/p' "$idp" | head -1)
  [ -z "$tmp" ] || rm -f "$tmp" "$tmp.tmp"
  [ "${nx:-0}" -ge 2 ]
}
