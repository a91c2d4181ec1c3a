#!/usr/bin/env bash
# scripts/experiments/segment_fandisk.sh — the paper's Fig. 16: fandisk sampled with 200k points,
# segmented by `vcm segment` (§8), scored against the mesh's smooth patches (triangles grouped
# across edges whose dihedral angle is below 30°) by the adjusted Rand index on the points farther
# than r from every patch border; writes docs/figures/segment_fandisk.png and prints the figures
# (then a sweep of the distance cap σ and one of τ, each value a full `vcm segment` run).
#
# Usage: scripts/experiments/segment_fandisk.sh [BUILD_DIR]        (from the repository root)
# Environment (defaults in brackets):
#   MESH     [examples/data/meshes/fandisk.off]   POINTS [200000]   SEED [1]
#   RADIUS   r [0.008]   OFFSET  R [0.2]   ANGLE  --min-angle and patch angle [30]
#   TAU      τ of the main run (the figure) [unset: vcm's choice, the largest gap of the diagram]
#   CAP      --distance-cap σ of the main run [unset: vcm's choice, 5r]
#   CAPS     σ values of the first sweep, τ automatic ["3 4 5 6 7" times r, and inf; empty: none]
#   TAUS     τ values of the second sweep, plain g (σ = inf) ["0.1 0.06 0.04 0.02"; empty: none]
#   FIGURE   [docs/figures/segment_fandisk.png]
# Needs python3 with numpy and matplotlib (Debian: python3-matplotlib); installs nothing.
set -euo pipefail
build_dir=${1:-build}
mesh=${MESH:-examples/data/meshes/fandisk.off}
points=${POINTS:-200000}
seed=${SEED:-1}
radius=${RADIUS:-0.008}
offset=${OFFSET:-0.2}
angle=${ANGLE:-30}
taus=${TAUS-"0.1 0.06 0.04 0.02"}
caps=${CAPS-"$(awk -v r="$radius" 'BEGIN { for (m = 3; m <= 7; ++m) printf "%g ", m * r }') inf"}
tau_arguments=()
[[ -n "${TAU:-}" ]] && tau_arguments=(--persistence "$TAU")
[[ -n "${CAP:-}" ]] && tau_arguments+=(--distance-cap "$CAP")
figure=${FIGURE:-docs/figures/segment_fandisk.png}
here=$(dirname "$0")
export VCM="${VCM:-$build_dir/vcm}"  # segment_fandisk.py draws the clouds with `vcm render`
fail() { echo "segment_fandisk.sh: $*" >&2; exit 2; }
[[ -x "$build_dir/vcm" ]] || fail "no vcm program in '$build_dir'"
[[ -x "$build_dir/bench/segment_tool" ]] || fail "no bench/segment_tool in '$build_dir'"
[[ -f "$mesh" ]] || fail "no mesh at '$mesh' (set MESH)"
python=${PYTHON:-}
for candidate in python3 /usr/bin/python3; do
  [[ -n "$python" ]] && break
  "$candidate" -c "import numpy, matplotlib" 2> /dev/null && python=$candidate
done
[[ -n "$python" ]] || fail "no python3 with numpy and matplotlib (Debian: python3-matplotlib; or set PYTHON)"

work=$(mktemp -d "${TMPDIR:-/tmp}/vcm_fandisk.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$build_dir/vcm" sample "$mesh" -n "$points" --seed "$seed" -o "$work/fandisk.ply" 2> /dev/null
"$build_dir/bench/segment_tool" patches "$mesh" "$angle" "$work/fandisk.ply" "$work/truth.txt" > /dev/null
echo "fandisk: $points points (seed $seed), r = $radius, R = $offset, --min-angle $angle, patches: dihedral < $angle deg"
echo "program: $build_dir/vcm ($(git rev-parse --short HEAD 2> /dev/null || echo unknown)), $(nproc) cores"
/usr/bin/time -f "wall %e s, peak %M KiB" "$build_dir/vcm" segment "$work/fandisk.ply" -o "$work/segmented.ply" \
  -r "$radius" -R "$offset" --min-angle "$angle" "${tau_arguments[@]}" --diagram "$work/diagram.csv" 2> "$work/log.txt" | tee "$work/stdout.txt"
grep -E "features done|sigma =|segmentation done|wall" "$work/log.txt"
mkdir -p "$(dirname "$figure")"
"$python" "$here/segment_fandisk.py" "$work/segmented.ply" "$work/truth.txt" "$work/diagram.csv" "$radius" "$figure"
echo "figure: $figure"
for cap in $caps; do
  k_tau=$("$build_dir/vcm" segment "$work/fandisk.ply" -o "$work/sweep.ply" -r "$radius" -R "$offset" --min-angle "$angle" \
    --distance-cap "$cap" --diagram "$work/sweep.csv" 2> /dev/null | sed 's/.*tau = \([^ ]*\).*/\1/')
  echo "sigma $cap (tau $k_tau): $("$python" "$here/segment_fandisk.py" "$work/sweep.ply" "$work/truth.txt" "$work/sweep.csv" "$radius" \
    "$work/sweep.png" | grep -E "^(segments|ari_interior|ari_all) " | tr '\n' ' ')"
done
for tau in $taus; do
  "$build_dir/vcm" segment "$work/fandisk.ply" -o "$work/sweep.ply" -r "$radius" -R "$offset" --min-angle "$angle" \
    --distance-cap inf --persistence "$tau" --diagram "$work/sweep.csv" 2> /dev/null > /dev/null
  echo "tau $tau: $("$python" "$here/segment_fandisk.py" "$work/sweep.ply" "$work/truth.txt" "$work/sweep.csv" "$radius" \
    "$work/sweep.png" | grep -E "^(segments|ari_interior|ari_all) " | tr '\n' ' ')"
done
