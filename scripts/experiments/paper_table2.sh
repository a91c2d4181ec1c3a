#!/usr/bin/env bash
# scripts/experiments/paper_table2.sh — the paper's Table 2 (§7.3.1): a unit icosahedron sampled
# with 100k points, noise uniform in a ball of radius 0 / 0.02 / 0.05 / 0.1, R = 20 and the table's
# r; δ∞, δ1, α1 (detected D → real R) and δ′∞, δ′1 (R → D) from `vcm evaluate --features`, beside
# the paper's figures. Every row uses the same settings: --min-angle 30 (the icosahedron's creases
# are 41.8°) and --edges-only (l2/l3 ≥ 4: the paper discards corners "based on the ratio between
# the second and third eigenvalues"); the same rows without --edges-only are given too.
# Writes docs/experiments/paper_table2.md, paper_table2.csv, docs/figures/paper_table2_icosahedron.png.
# Usage: bash scripts/experiments/paper_table2.sh [BUILD_DIR]   (EXPERIMENTS_QUICK=1: 10k points)
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
n=$(scale 100000)
rows="0 0.05
0 0.1
0.02 0.1
0.05 0.1
0.1 0.15"
: >"$work/runs.txt"
while read -r noise r; do
  cloud="$work/ico_$noise.ply"
  if [[ ! -f "$cloud" ]]; then
    "$vcm" sample icosahedron -n "$n" --noise "$noise" --seed 1 -o "$cloud" --features "$work/features.ply" 2>/dev/null
  fi
  for variant in edges-only all; do
    extra=(); [[ "$variant" == edges-only ]] && extra=(--edges-only)
    est="$work/est_${noise}_${r}_$variant.ply"
    secs=$(timed "$vcm" estimate "$cloud" -o "$est" -R 20 -r "$r" --min-angle 30 "${extra[@]}")
    json="$work/eval_${noise}_${r}_$variant.json"
    "$vcm" evaluate "$est" "$cloud" --features "$work/features.ply" --distance "$r" --json "$json" >/dev/null
    echo "$noise $r $variant $secs $json $est" >>"$work/runs.txt"
    echo "table 2: noise $noise r $r $variant: ${secs} s" >&2
  done
done <<<"$rows"
"$python" "$here/paper_table2.py" "$work/runs.txt" "$n" "$fragments/paper_table2.md" \
  "$fragments/paper_table2.csv" "$figures/paper_table2_icosahedron.png" "$work/features.ply" "$vcm"
echo "wrote docs/experiments/paper_table2.md" >&2
