#!/usr/bin/env bash
# The harness's scripts never write over anything but a regular file: sph-run with --out (or
# --fields-out) a directory or a symbolic link, and sph-probe-average's outputs a directory, exit 3 with
# one line naming the path and leave it as it was; a run whose outputs are regular files writes both;
# sph-probe-average refuses a non-number in the metadata it reads (exit 2).
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/test-out-check.XXXXXX"); trap 'rm -rf "$work"' EXIT
fails=0
bad() { echo "FAIL $1: $2"; fails=$((fails + 1)); }
# a command that writes "t" to the path after -o and "f" to the path after --fields
writer="$work/writer.sh"
printf '#!/bin/sh\nwhile [ $# -gt 0 ]; do case $1 in -o) echo t >"$2"; shift ;; --fields) echo f >"$2"; shift ;; esac; shift; done\n' >"$writer"
chmod +x "$writer"
expect3() { # name path-that-must-stay command...
  local name=$1 keep=$2; shift 2
  local before after
  before=$(ls -ld "$keep")
  "$@" >"$work/$name.out" 2>"$work/$name.err"; rc=$?
  after=$(ls -ld "$keep")
  if [ $rc -ne 3 ]; then bad "$name" "exit $rc, expected 3"
  elif ! grep -q "not a regular file" "$work/$name.err"; then bad "$name" "no message: $(cat "$work/$name.err")"
  elif [ "$before" != "$after" ]; then bad "$name" "$keep changed"
  else echo "ok $name: $(grep 'not a regular file' "$work/$name.err")"; fi
}
mkdir "$work/adir"
expect3 out_dir "$work/adir" "$here/sph-run" --out "$work/adir" -- "$writer"
ln -s "$work/target" "$work/alink"
expect3 fields_link "$work/alink" "$here/sph-run" --out "$work/r.csv" --fields-out "$work/alink" -- "$writer"
[ ! -e "$work/target" ] || bad fields_link "the link's target was written"
SPH_VALIDATE_PROGRESS=0 "$here/sph-run" --out "$work/r.csv" --fields-out "$work/r.fields.csv" -- "$writer" >/dev/null 2>&1 \
  && [ "$(cat "$work/r.csv")" = t ] && [ "$(cat "$work/r.fields.csv")" = f ] && echo "ok regular: both written" \
  || bad regular "the run's two files were not written"
mkdir "$work/p-patch.csv"
printf '# probe_stress: 0.5, 0.5\n# kh: 1.3\nt,ux\n' >"$work/run.csv"
printf '# nx: 3\n# ny: 3\n# dx: 0.5\n# fields_grid: 3 x 3\nt,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz\n' >"$work/run.fields.csv"
expect3 probe_dir "$work/p-patch.csv" "$here/sph-probe-average" "$work/run.csv" "$work/run.fields.csv" "$work/p"
sed -i 's/# kh: 1.3/# kh: 1.3x/' "$work/run.csv"
"$here/sph-probe-average" "$work/run.csv" "$work/run.fields.csv" "$work/q" 2>"$work/num.err"; rc=$?
if [ $rc -eq 2 ] && grep -q "'1.3x'.* is not a number" "$work/num.err"; then echo "ok bad_kh: $(cat "$work/num.err")"
else bad bad_kh "exit $rc: $(cat "$work/num.err")"; fi
exit $((fails > 0))
