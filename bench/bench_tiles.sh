#!/usr/bin/env bash
# bench/bench_tiles.sh — `vcm estimate` in one piece against `--tile-points` (tiles with exact
# halos, docs/method.md "Tiles"), side by side on one cloud: wall time, peak resident memory,
# tile count and halo overhead (points processed per point owned), and the ratios to the
# in-core run. Medians of RUNS runs, the variants alternating (in-core, then each tile size).
#
#   bash bench/bench_tiles.sh [BUILD_DIR]            (default build/; needs hyperfine-free
#                                                     /usr/bin/time and python3-open3d to strip)
# Variables: N points [1000000], SHAPE [icosahedron], NOISE [0.002], TILES tile sizes
#   ["250000 100000"], RUNS [3], PYTHON [/usr/bin/python3], WORK_DIR [a temporary folder].
# The cloud is `vcm sample SHAPE -n N --noise NOISE --seed 1` stripped to x y z (binary PLY of
# doubles, bench_vs_open3d.py strip), so that no ground-truth column is read into memory.
set -euo pipefail
build_dir=${1:-build}
vcm_program="$build_dir/vcm"
script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
count=${N:-1000000}
shape=${SHAPE:-icosahedron}
noise=${NOISE:-0.002}
tile_sizes=${TILES:-"250000 100000"}
runs=${RUNS:-3}
python=${PYTHON:-/usr/bin/python3}
work_dir=${WORK_DIR:-$(mktemp -d)}
[ -n "${WORK_DIR:-}" ] || trap 'rm -rf "$work_dir"' EXIT
[ -x "$vcm_program" ] || { echo "bench_tiles: $vcm_program is not built" >&2; exit 1; }

"$vcm_program" sample "$shape" -n "$count" --noise "$noise" --seed 1 -o "$work_dir/truth.ply" 2> /dev/null
"$python" "$script_dir/bench_vs_open3d.py" strip "$work_dir/truth.ply" "$work_dir/cloud.ply"
echo "# $shape, $count points, noise $noise, default radii; $(nproc) cores; load $(cut -d' ' -f1 /proc/loadavg)"
echo "# revision $(git -C "$script_dir" rev-parse --short HEAD 2> /dev/null || echo unknown)"

variants=(0 $tile_sizes)
declare -A walls peaks
for run in $(seq "$runs"); do
  for tiles in "${variants[@]}"; do
    extra=()
    [ "$tiles" = 0 ] || extra=(--tile-points "$tiles")
    log="$work_dir/log_$tiles.txt"
    /usr/bin/time -v "$vcm_program" estimate "$work_dir/cloud.ply" -o "$work_dir/out_$tiles.ply" "${extra[@]}" > "$log" 2>&1
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {split($2, t, ":"); print (length(t) == 3 ? t[1] * 3600 + t[2] * 60 + t[3] : t[1] * 60 + t[2])}' "$log")
    peak=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$log")
    walls[$tiles]+="$wall "
    peaks[$tiles]+="$peak "
    [ "$tiles" = 0 ] || grep -o '[0-9]* tiles, halo .* points processed per point owned' "$log" > "$work_dir/tiles_$tiles.txt"
  done
done

median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{v[NR] = $1} END {print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2)}'; }
base_wall=$(echo "${walls[0]}" | median)
base_peak=$(echo "${peaks[0]}" | median)
printf '| variant | wall (s, median of %d) | µs/point | peak RSS (MB) | bytes/point | time / in-core | peak / in-core | tiles |\n' "$runs"
printf '|---|---|---|---|---|---|---|---|\n'
for tiles in "${variants[@]}"; do
  wall=$(echo "${walls[$tiles]}" | median)
  peak=$(echo "${peaks[$tiles]}" | median)
  label="in core"
  detail="-"
  if [ "$tiles" != 0 ]; then label="--tile-points $tiles"; detail=$(cat "$work_dir/tiles_$tiles.txt"); fi
  awk -v l="$label" -v w="$wall" -v p="$peak" -v n="$count" -v bw="$base_wall" -v bp="$base_peak" -v d="$detail" \
    'BEGIN {printf "| %s | %.2f | %.1f | %.0f | %.0f | %.2f | %.2f | %s |\n", l, w, w / n * 1e6, p / 1024, p * 1024 / n, w / bw, p / bp, d}'
done
