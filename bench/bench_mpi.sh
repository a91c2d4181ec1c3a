#!/usr/bin/env bash
# bench/bench_mpi.sh — `mpirun -np K vcm estimate` against one process (docs/scale.md), one
# thread per process: what sharing the tiles gains.
#
# Usage: bench/bench_mpi.sh [BUILD_DIR]        (run from the repository root; BUILD_DIR [build]
#        holds a vcm built with MPI: `vcm --version` says "MPI: Open MPI ...")
#
# In: `vcm sample icosahedron -n POINTS --noise 0.002` (default radii). Out, on stdout: the
# median wall time over RUNS alternations of
#   in core     vcm estimate CLOUD -o OUT.ply --threads 1
#   tiled       the same with --tile-points T, T the tile size the shared run picks (its stderr)
#   mpirun -np  mpirun -np PROCESSES vcm estimate CLOUD -o OUT.ply --threads 1
#   streamed    vcm estimate CLOUD -o OUT.ply --threads 1 --out-of-core --tile-points T
#   mpirun streamed  the same under mpirun -np PROCESSES (each process keeps only its own tiles)
# and the ratios in core / mpirun and tiled / mpirun (the target: 1.5 or more at K = 2), streamed
# / mpirun streamed; each shared output is checked against its one-process run byte for byte. Every process reads the whole
# file, so the reading is in each time. The 1-minute load average is printed before each run: on
# a shared machine compare runs side by side.
#
# Environment: POINTS [400000], PROCESSES [2], RUNS [3], MPIRUN [mpirun], WORK_DIR [a temporary
# folder, removed at the end].
set -euo pipefail

build_dir=${1:-build}
vcm_program="$build_dir/vcm"
points=${POINTS:-400000}
processes=${PROCESSES:-2}
runs=${RUNS:-3}
mpirun_program=${MPIRUN:-mpirun}
"$vcm_program" --version | grep -q "MPI: no" && { echo "bench_mpi: $vcm_program is built without MPI" >&2; exit 1; }

launcher=("$mpirun_program" -np "$processes")
# Open MPI refuses root without this (containers, CI).
if [ "$(id -u)" -eq 0 ] && "$mpirun_program" --version 2>&1 | grep -qiE "open.?mpi|openrte"; then launcher+=(--allow-run-as-root); fi
if [ -n "${WORK_DIR:-}" ]; then
  work_dir=$WORK_DIR
  mkdir -p "$work_dir"
else
  work_dir=$(mktemp -d)
  trap 'rm -rf "$work_dir"' EXIT
fi
cloud="$work_dir/icosahedron_$points.ply"
"$vcm_program" sample icosahedron -n "$points" --noise 0.002 -o "$cloud" 2>/dev/null

# The wall time of a command, in seconds, its stderr kept in $work_dir/last.log.
seconds_of() {
  local start end
  start=$(date +%s.%N)
  "$@" 2>"$work_dir/last.log" || { cat "$work_dir/last.log" >&2; exit 1; }
  end=$(date +%s.%N)
  awk -v start="$start" -v end="$end" 'BEGIN { printf "%.3f\n", end - start }'
}
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
load() { cut -d' ' -f1 /proc/loadavg; }

# The tile size the shared run picks, from its deal line, for the tiled one-process run.
"${launcher[@]}" "$vcm_program" estimate "$cloud" -o "$work_dir/shared.ply" --threads 1 2>"$work_dir/last.log"
tile_points=$(sed -n 's/.* tiles of at most \([0-9]*\) points.*/\1/p' "$work_dir/last.log")
[ -n "$tile_points" ] || { echo "bench_mpi: the shared run made one tile:" >&2; cat "$work_dir/last.log" >&2; exit 1; }
grep '^\[vcm\] .* processes: ' "$work_dir/last.log"

in_core=() tiled=() shared=() streamed=() shared_streamed=()
for ((run = 1; run <= runs; ++run)); do
  echo "run $run: load $(load)"
  in_core+=("$(seconds_of "$vcm_program" estimate "$cloud" -o "$work_dir/in_core.ply" --threads 1)")
  tiled+=("$(seconds_of "$vcm_program" estimate "$cloud" -o "$work_dir/tiled.ply" --threads 1 --tile-points "$tile_points")")
  shared+=("$(seconds_of "${launcher[@]}" "$vcm_program" estimate "$cloud" -o "$work_dir/shared.ply" --threads 1)")
  streamed+=("$(seconds_of "$vcm_program" estimate "$cloud" -o "$work_dir/streamed.ply" --threads 1 --out-of-core --tile-points "$tile_points")")
  shared_streamed+=("$(seconds_of "${launcher[@]}" "$vcm_program" estimate "$cloud" -o "$work_dir/shared_streamed.ply" --threads 1 --out-of-core --tile-points "$tile_points")")
  echo "  in core ${in_core[-1]} s, tiled ${tiled[-1]} s, mpirun -np $processes ${shared[-1]} s, streamed ${streamed[-1]} s, mpirun -np $processes streamed ${shared_streamed[-1]} s"
done
cmp "$work_dir/tiled.ply" "$work_dir/shared.ply" || { echo "bench_mpi: the shared output differs from the tiled one" >&2; exit 1; }
cmp "$work_dir/streamed.ply" "$work_dir/shared_streamed.ply" || { echo "bench_mpi: the streamed shared output differs from one process's" >&2; exit 1; }

median_in_core=$(median "${in_core[@]}") median_tiled=$(median "${tiled[@]}") median_shared=$(median "${shared[@]}")
printf '%s points, --threads 1, median of %d (load now %s)\n' "$points" "$runs" "$(load)"
printf '  one process, in core            %8.2f s\n' "$median_in_core"
printf '  one process, --tile-points %-6s %7.2f s\n' "$tile_points" "$median_tiled"
printf '  mpirun -np %-2s                   %8.2f s   (same bytes as the tiled run)\n' "$processes" "$median_shared"
median_streamed=$(median "${streamed[@]}") median_shared_streamed=$(median "${shared_streamed[@]}")
printf '  one process, --out-of-core     %8.2f s\n' "$median_streamed"
printf '  mpirun -np %-2s --out-of-core     %8.2f s   (same bytes as the one-process --out-of-core run)\n' "$processes" "$median_shared_streamed"
awk -v in_core="$median_in_core" -v tiled="$median_tiled" -v shared="$median_shared" \
  -v streamed="$median_streamed" -v shared_streamed="$median_shared_streamed" \
  'BEGIN { printf "  speed-up: %.2fx over in core, %.2fx over tiled; streamed %.2fx over one process streamed, %.2fx over in core\n", in_core / shared, tiled / shared, streamed / shared_streamed, in_core / shared_streamed }'
