#!/usr/bin/env bash
# scripts/experiments/monte_carlo.sh — error against time of the Monte-Carlo VCM estimators on a
# 5k-point sphere (bench/bench_monte_carlo.cpp), plotted to docs/figures/monte_carlo_convergence.png
# with the table in docs/experiments/monte_carlo.md. Needs python3-matplotlib (install-deps.sh).
# Usage: bash scripts/experiments/monte_carlo.sh [BUILD_DIR]   (default: build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
cmake -S "$root" -B "$build" -DVCM_BUILD_BENCH=ON >/dev/null
cmake --build "$build" --target bench_monte_carlo -j "${JOBS:-2}" >/dev/null
mkdir -p "$root/docs/figures" "$root/docs/experiments"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$build/bench/bench_monte_carlo" >"$work/results.csv" 2>"$work/summary.txt"
cat "$work/summary.txt" >&2
cp "$work/results.csv" "$root/docs/experiments/monte_carlo.csv"
# Debian's python3-matplotlib lives in the system interpreter; a pyenv python3 earlier on PATH lacks it.
python="${PYTHON:-python3}"
"$python" -c "import matplotlib" 2>/dev/null || python=/usr/bin/python3
"$python" "$root/scripts/experiments/monte_carlo_plot.py" "$work/results.csv" "$work/summary.txt" \
  "$root/docs/figures/monte_carlo_convergence.png" "$root/docs/experiments/monte_carlo.md"
echo "wrote docs/figures/monte_carlo_convergence.png and docs/experiments/monte_carlo.md" >&2
