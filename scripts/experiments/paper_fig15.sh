#!/usr/bin/env bash
# scripts/experiments/paper_fig15.sh — the paper's Fig. 15 (§7.3.2): sharp edges of low external
# angle on the folded rectangle (two 1 × 2 faces, `vcm sample folded-rectangle --angle A`), 100k
# points, A = 30° down to 2° and a flat control (0°), every run with the same R, r and threshold,
# as the paper: R = 20 (as Table 2), r = 0.05, --min-angle 1 (T = ½(α − sin α)/α at 1°, below the
# smallest angle shown; the paper does not give its T). Figures: the oriented-set distances of
# §7.3.1 against the true fold and precision / recall of the points within r of it.
# Writes docs/experiments/paper_fig15.md, paper_fig15.csv, docs/figures/paper_fig15_folded.png.
# Usage: bash scripts/experiments/paper_fig15.sh [BUILD_DIR]   (EXPERIMENTS_QUICK=1: 10k points)
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
n=$(scale 100000)
R=20; r=0.05; min_angle=1
: >"$work/runs.txt"
for angle in 30 10 5 3 2 0; do
  cloud="$work/fold_$angle.ply"
  "$vcm" sample folded-rectangle --angle "$angle" -n "$n" --seed 1 -o "$cloud" --features "$work/features_$angle.ply" 2>/dev/null
  est="$work/est_$angle.ply"
  secs=$(timed "$vcm" estimate "$cloud" -o "$est" -R "$R" -r "$r" --min-angle "$min_angle")
  features=(--features "$work/features_$angle.ply")
  [[ "$angle" == 0 ]] && features=()
  "$vcm" evaluate "$est" "$cloud" "${features[@]}" --distance "$r" --json "$work/eval_$angle.json" >/dev/null
  echo "$angle $secs $work/eval_$angle.json $est $cloud" >>"$work/runs.txt"
  echo "fig 15: angle $angle: ${secs} s" >&2
done
"$python" "$here/paper_fig15.py" "$work/runs.txt" "$n" "$R" "$r" "$min_angle" "$fragments/paper_fig15.md" \
  "$fragments/paper_fig15.csv" "$figures/paper_fig15_folded.png"
echo "wrote docs/experiments/paper_fig15.md" >&2
