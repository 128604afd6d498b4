# Sourced by the harness's scripts (sph-run, sph-ablation, sph-probe-average): out_check NAME PATH...
# refuses (exit 3, one line naming PATH) an output that exists and is not a regular file (a link, a
# directory, a device, a pipe), or its .tmp sibling that is not; an output is only ever replaced by a
# rename of a complete temporary file.
out_check() {
  local name=$1 f
  shift
  for f in "$@"; do
    if [ -L "$f" ] || { [ -e "$f" ] && [ ! -f "$f" ]; }; then
      echo "$name: $f exists and is not a regular file; refusing to replace it" >&2
      exit 3
    fi
  done
}
