#!/usr/bin/env bash
# bench/bench_segment_1m.sh — the §8 stages (Rips graph, geodesic distance, persistence-based
# clustering) against `vcm estimate` on the same cloud: the unit icosahedron sampled with 1M
# points. The stage times are the ones `vcm segment` prints ("segmentation done (X s)" covers
# graph + g + ToMATo; "curvatures and features done (Y s)" is the estimate pipeline so far); the
# estimate itself is also timed end to end as its own program.
#
# Usage: bench/bench_segment_1m.sh [BUILD_DIR]        (run from the repository root)
# Environment (defaults in brackets):
#   POINTS [1000000]   RUNS [1]   SEED [1]   NOISE [0]
#   RADII  "R r" ["0.2 0.032"]   MU  --rips-radius [unset: vcm's default]
#   THREADS  passed as --threads when set [unset: all cores]
set -euo pipefail
build_dir=${1:-build}
vcm_program="$build_dir/vcm"
cloud_tool=${CLOUD_TOOL:-$build_dir/bench/make_icosahedron_cloud}
point_count=${POINTS:-1000000}
run_count=${RUNS:-1}
read -r offset_radius convolution_radius <<< "${RADII:-0.2 0.032}"
extra=()
[[ -n "${THREADS:-}" ]] && extra+=(--threads "$THREADS")
fail() { echo "bench_segment_1m.sh: $*" >&2; exit 1; }
[[ -x "$vcm_program" ]] || fail "no vcm program at '$vcm_program'"
[[ -x "$cloud_tool" ]] || fail "no make_icosahedron_cloud at '$cloud_tool'"
[[ -x /usr/bin/time ]] || fail "/usr/bin/time (GNU time) is not installed"

work_dir=$(mktemp -d "${TMPDIR:-/tmp}/vcm_bench_segment.XXXXXX")
trap 'rm -rf "$work_dir"' EXIT
cloud="$work_dir/icosahedron.ply"
"$cloud_tool" "$cloud" --count "$point_count" --seed "${SEED:-1}" --noise "${NOISE:-0}"
echo "vcm segment vs vcm estimate: $point_count points on the unit icosahedron, R = $offset_radius, r = $convolution_radius"
echo "program: $vcm_program ($(git rev-parse --short HEAD 2> /dev/null || echo unknown)), $(nproc) cores, threads: ${THREADS:-all}"
mu_arguments=()
[[ -n "${MU:-}" ]] && mu_arguments=(--rips-radius "$MU")
printf '%4s %14s %14s %16s %18s %16s %8s\n' run "estimate s" "segment s" "its estimate s" "graph+g+ToMATo s" "peak MiB seg" K
for run in $(seq 1 "$run_count"); do
  /usr/bin/time -f "%e %M" -o "$work_dir/estimate_time.txt" "$vcm_program" estimate "$cloud" -o "$work_dir/estimate.ply" \
    -R "$offset_radius" -r "$convolution_radius" "${extra[@]}" 2> /dev/null
  /usr/bin/time -f "%e %M" -o "$work_dir/segment_time.txt" "$vcm_program" segment "$cloud" -o "$work_dir/segment.ply" \
    -R "$offset_radius" -r "$convolution_radius" "${mu_arguments[@]}" "${extra[@]}" > "$work_dir/stdout.txt" 2> "$work_dir/log.txt"
  estimate_seconds=$(cut -d' ' -f1 "$work_dir/estimate_time.txt")
  read -r segment_seconds segment_peak < "$work_dir/segment_time.txt"
  pipeline_seconds=$(sed -n 's/.*curvatures and features done (\([0-9.]*\) s).*/\1/p' "$work_dir/log.txt")
  stage_seconds=$(sed -n 's/.*segmentation done (\([0-9.]*\) s).*/\1/p' "$work_dir/log.txt")
  clusters=$(sed -n 's/.*segments K = \([0-9]*\),.*/\1/p' "$work_dir/stdout.txt")
  printf '%4s %14s %14s %16s %18s %16.1f %8s\n' "$run" "$estimate_seconds" "$segment_seconds" "$pipeline_seconds" \
    "$stage_seconds" "$(echo "$segment_peak / 1024" | bc -l)" "$clusters"
done
echo
grep -E "graph:|segmentation done" "$work_dir/log.txt"
cat "$work_dir/stdout.txt"
