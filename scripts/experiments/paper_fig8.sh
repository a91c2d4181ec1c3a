#!/usr/bin/env bash
# scripts/experiments/paper_fig8.sh — the paper's Fig. 8 (§6.1): mean deviation of the estimated
# principal directions from the exact ones on z = sin(3x) + cos(y) ([0,1]²) and
# z = exp(−x²) + exp(−y²) ([−½,½]²), 100k points uniform in the domain, for a grid of offset radii
# R and convolution radii r around the paper's Fig. 7 choice (R = 1, r = 0.055), on the 90% of the
# points farthest from the border of the domain (`vcm evaluate --keep-fraction 0.9`).
# Writes docs/experiments/paper_fig8.md, paper_fig8.csv, docs/figures/paper_fig8_deviation.png.
# Usage: bash scripts/experiments/paper_fig8.sh [BUILD_DIR]   (EXPERIMENTS_QUICK=1: 10k points, 2 × 2 grid)
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
n=$(scale 100000)
Rs="0.25 0.5 1"; rs="0.03 0.055 0.08"
[[ "$quick" == 1 ]] && { Rs="0.5 1"; rs="0.055 0.08"; }
: >"$work/runs.txt"
for shape in sincos exp; do
  cloud="$work/$shape.ply"
  "$vcm" sample "$shape" -n "$n" --seed 1 -o "$cloud" 2>/dev/null
  for R in $Rs; do
    for r in $rs; do
      est="$work/est_${shape}_${R}_$r.ply"
      secs=$(timed "$vcm" estimate "$cloud" -o "$est" -R "$R" -r "$r")
      json="$work/eval_${shape}_${R}_$r.json"
      "$vcm" evaluate "$est" "$cloud" --keep-fraction 0.9 --json "$json" >/dev/null 2>&1
      "$vcm" evaluate "$est" "$cloud" --keep-fraction 0.7 --json "${json%.json}_70.json" >/dev/null 2>&1
      keep="$est"; [[ "$R" == 1 && "$r" == 0.055 ]] || { keep=-; rm -f "$est"; }
      echo "$shape $R $r $secs $json $keep $cloud" >>"$work/runs.txt"
      echo "fig 8: $shape R $R r $r: ${secs} s" >&2
    done
  done
done
"$python" "$here/paper_fig8.py" "$work/runs.txt" "$n" "$fragments/paper_fig8.md" "$fragments/paper_fig8.csv" \
  "$figures/paper_fig8_deviation.png" "$figures/paper_fig7_directions.png"
echo "wrote docs/experiments/paper_fig8.md" >&2
