#!/usr/bin/env bash
# scripts/experiments/paper_jet.sh — the paper's §6.2 comparisons with CGAL's jet fitting
# (bench/bench_jet_fitting: CGAL::Monge_via_jet_fitting, degree 2, on the K nearest neighbours):
#  Fig. 10: z = sin(3x) + cos(y), 100k points plus 50,000 in the band |x − y| ≤ 0.025 of the
#           diagonal (`vcm sample sincos --diagonal-band`), against the same cloud without the band;
#           VCM at the paper's Fig. 7 radii (R = 1, r = 0.055), jet fitting with K = 30, 100, 300.
#  Fig. 11: the half-cylinder of radius 0.1 joined to the planes y = ±0.1 (`cylinder-planes`),
#           100k points, noise 0 / 0.02 / 0.05 / 0.1; VCM with R = 0.1 (the reach inside the slab),
#           r = 0.05 at every noise level, jet fitting with K = 200 (the paper's) and 600 (about the
#           number of points in the VCM's B(p, 0.05)).
# Deviations of d1 (the direction of larger |κ|), on the 90% of points farthest from the border.
# Writes docs/experiments/paper_jet.md, paper_jet.csv, docs/figures/paper_fig10_band.png,
# paper_fig11_cylinder.png.
# Usage: bash scripts/experiments/paper_jet.sh [BUILD_DIR]   (EXPERIMENTS_QUICK=1: 10k points)
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
jet="$build/bench/bench_jet_fitting"
[[ -x "$jet" ]] || { echo "paper_jet.sh: no $jet (configure with -DVCM_BUILD_BENCH=ON, CGAL needed)" >&2; exit 2; }
n=$(scale 100000)
band=$(scale 50000)
: >"$work/runs.txt"
run_case() {  # figure label cloud R r ks...
  local fig=$1 label=$2 cloud=$3 R=$4 r=$5; shift 5
  local est="$work/est_$label.ply" secs
  secs=$(timed "$vcm" estimate "$cloud" -o "$est" -R "$R" -r "$r")
  echo "$fig $label vcm R=$R,r=$r $secs $est $cloud" >>"$work/runs.txt"
  echo "jet: $label vcm: ${secs} s" >&2
  for k in "$@"; do
    local out="$work/jet_${label}_$k.csv" line
    line=$("$jet" "$cloud" --k "$k" --keep-fraction 0.9 -o "$out")
    echo "$fig $label jet k=$k $(sed 's/.*seconds=//' <<<"$line") $out $cloud" >>"$work/runs.txt"
    echo "jet: $label jet k=$k: $line" >&2
  done
}
# Fig. 10
"$vcm" sample sincos -n "$n" --seed 1 -o "$work/sincos.ply" 2>/dev/null
"$vcm" sample sincos -n "$n" --seed 1 --diagonal-band --band-count "$band" -o "$work/sincos_band.ply" 2>/dev/null
run_case fig10 sincos "$work/sincos.ply" 1 0.055 30 100 300
run_case fig10 sincos_band "$work/sincos_band.ply" 1 0.055 30 100 300
# Fig. 11
for noise in 0 0.02 0.05 0.1; do
  "$vcm" sample cylinder-planes -n "$n" --seed 1 --noise "$noise" -o "$work/cyl_$noise.ply" 2>/dev/null
  run_case fig11 "cyl_$noise" "$work/cyl_$noise.ply" 0.1 0.05 200 600
done
"$python" "$here/paper_jet.py" "$work/runs.txt" "$n" "$band" "$fragments/paper_jet.md" "$fragments/paper_jet.csv" \
  "$figures/paper_fig10_band.png" "$figures/paper_fig11_cylinder.png"
echo "wrote docs/experiments/paper_jet.md" >&2
