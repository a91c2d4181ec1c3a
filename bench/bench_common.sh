# shellcheck shell=bash
# bench/bench_common.sh — sourced by the bench/*.sh scripts: the helpers they share.

# Sets work_dir: $WORK_DIR (created if missing, kept), else a new temporary folder named after
# PREFIX, removed when the script exits.
bench_work_dir() {
  if [[ -n "${WORK_DIR:-}" ]]; then
    work_dir=$WORK_DIR
    mkdir -p "$work_dir"
  else
    work_dir=$(mktemp -d "${TMPDIR:-/tmp}/$1.XXXXXX")
    trap 'rm -rf "$work_dir"' EXIT
  fi
}

# Median of the numbers on standard input, one per line ("n/a" if none).
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "n/a"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
