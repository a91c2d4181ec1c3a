#!/usr/bin/env bash
# scripts/experiments/paper_real.sh — the paper's Fig. 9 (mean absolute curvature κ1 + κ2 of real
# models) and Figs. 1 / 14 (sharp features of real models) on the meshes of examples/data/meshes
# (the paper's Horse, Max Planck, Caesar and Bimba scans are not available here): each mesh sampled
# uniformly by area with 200k points (the issue's size) (`vcm sample MESH`), `vcm estimate` with its default radii
# (r: B(p, r) holds ~50 points; R = min(r, that radius) = r) and threshold (--min-angle 30); for the CAD model the
# detected edges are scored against the mesh's sharp edges (dihedral angle > 30°).
# Writes docs/experiments/paper_real.md, docs/figures/paper_fig9_curvature.png,
# docs/figures/paper_fig14_features.png.
# Usage: bash scripts/experiments/paper_real.sh [BUILD_DIR]   (EXPERIMENTS_QUICK=1: 10k points)
# Environment: DATA [examples/data/meshes]
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
data="${DATA:-examples/data/meshes}"
n=$(scale 200000)
: >"$work/runs.txt"
for spec in curvature:bunny00 curvature:elephant features:fandisk features:blade; do
  kind=${spec%%:*}; model=${spec#*:}
  mesh="$data/$model.off"
  [[ -f "$mesh" ]] || { echo "paper_real.sh: no $mesh, skipped" >&2; continue; }
  cloud="$work/$model.ply"
  [[ -f "$cloud" ]] || "$vcm" sample "$mesh" -n "$n" --seed 1 -o "$cloud" --features "$work/${model}_features.ply" 2>/dev/null
  est="$work/est_$model.ply"
  if [[ ! -f "$est" ]]; then
    secs=$(timed "$vcm" estimate "$cloud" -o "$est")
    radii=$(grep -E "^\[vcm\] R = " "$work/last_stderr" | sed 's/^\[vcm\] //; s/, kernel.*//; s/ //g')
    counts=$(grep -E "features done" "$work/last_stderr" | sed 's/.*: //')
    r=$(sed 's/.*r=//' <<<"$radii")
    "$vcm" evaluate "$est" "$cloud" --features "$work/${model}_features.ply" --distance "$r" \
      --json "$work/eval_$model.json" >/dev/null 2>&1
    echo "$model $secs $radii $est $work/eval_$model.json $(wc -c <"$work/${model}_features.ply") ${counts// /_}" >>"$work/est.txt"
    echo "real: $model: ${secs} s, $radii" >&2
  fi
  echo "$kind $model" >>"$work/runs.txt"
done
"$python" "$here/paper_real.py" "$work/runs.txt" "$work/est.txt" "$n" "$fragments/paper_real.md" \
  "$figures/paper_fig9_curvature.png" "$figures/paper_fig14_features.png" "$vcm"
echo "wrote docs/experiments/paper_real.md" >&2
