# scripts/experiments/common.sh — sourced by scripts/experiments/paper_*.sh.
# Sets: root, build (BUILD_DIR argument or $root/build), vcm, python (one with numpy+matplotlib),
# quick (1 with EXPERIMENTS_QUICK=1), work (a temporary folder removed on exit), figures, fragments,
# and scale N (prints N, or N / 10 rounded, at least 2000, in quick mode).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
vcm="$build/vcm"
[[ -x "$vcm" ]] || { echo "$(basename "$0"): no vcm program in '$build' (build it, or pass the build folder)" >&2; exit 2; }
quick="${EXPERIMENTS_QUICK:-0}"
python="${PYTHON:-}"
for candidate in python3 /usr/bin/python3; do
  [[ -n "$python" ]] && break
  "$candidate" -c "import numpy, matplotlib" 2>/dev/null && python=$candidate
done
[[ -n "$python" ]] || { echo "$(basename "$0"): no python3 with numpy and matplotlib (Debian: python3-matplotlib)" >&2; exit 2; }
here="$root/scripts/experiments"
figures="$root/docs/figures"
fragments="$root/docs/experiments"
mkdir -p "$figures" "$fragments"
work="$(mktemp -d "${TMPDIR:-/tmp}/vcm_paper.XXXXXX")"
trap 'rm -rf "$work"' EXIT
scale() { if [[ "$quick" == 1 ]]; then local n=$(( $1 / 10 )); (( n < 2000 )) && n=2000; echo "$n"; else echo "$1"; fi; }
# Seconds of wall time of a command, its stderr kept in $work/last_stderr.
timed() { local t0 t1; t0=$(date +%s.%N); "$@" 2>"$work/last_stderr"; t1=$(date +%s.%N); echo "$t0 $t1" | awk '{printf "%.1f", $2-$1}'; }
