#!/usr/bin/env bash
# bench/bench_estimate_1m.sh — end-to-end wall time and peak memory of `vcm estimate` on the unit
# icosahedron sampled with 1M points, in two modes: `--normals-only` (read PLY → VCM → convolution
# → eigen-analysis → write PLY: the stages of issue 2's 10 s target) and the full default output
# (the same, then curvatures and features).
#
# Usage: bench/bench_estimate_1m.sh [BUILD_DIR]        (run from the repository root)
#   BUILD_DIR        holds the `vcm` program (default: build)
# Environment (defaults in brackets):
#   CLOUD_TOOL       make_icosahedron_cloud [BUILD_DIR/bench/make_icosahedron_cloud]
#   POINTS           points sampled [1000000]
#   RUNS             timed runs per (R, r) [5]; one untimed warm-up run precedes them
#   PAIRS            space-separated R:r pairs ["0.2:0.1 0.2:0.032"]
#   THREADS          passed as --threads when set [unset: vcm's default, all cores]
#   MODES            space-separated, each "normals-only" or "full" ["normals-only full"]
#   SEED, NOISE      of the sampled cloud [1, 0]
#
# Each run is `/usr/bin/time -v vcm estimate …` under hyperfine: hyperfine gives the wall times
# (median, min, max over RUNS), /usr/bin/time -v the "Maximum resident set size" of each run,
# whose median is printed. The wrapper adds one fork/exec (about a millisecond) to each time.
set -euo pipefail

build_dir=${1:-build}
vcm_program="$build_dir/vcm"
cloud_tool=${CLOUD_TOOL:-$build_dir/bench/make_icosahedron_cloud}
point_count=${POINTS:-1000000}
run_count=${RUNS:-5}
radius_pairs=${PAIRS:-"0.2:0.1 0.2:0.032"}
modes=${MODES:-"normals-only full"}
seed=${SEED:-1}
noise=${NOISE:-0}
thread_arguments=()
if [[ -n "${THREADS:-}" ]]; then thread_arguments=(--threads "$THREADS"); fi

fail() { echo "bench_estimate_1m.sh: $*" >&2; exit 1; }
[[ -x "$vcm_program" ]] || fail "no vcm program at '$vcm_program' (build the vcm_cli target, or pass BUILD_DIR)"
"$vcm_program" estimate --help > /dev/null 2>&1 || fail "'$vcm_program estimate --help' fails: is the estimate command built?"
[[ -x "$cloud_tool" ]] || fail "no make_icosahedron_cloud at '$cloud_tool' (build it from bench/, or set CLOUD_TOOL)"
command -v hyperfine > /dev/null || fail "hyperfine is not installed"
[[ -x /usr/bin/time ]] || fail "/usr/bin/time (GNU time) is not installed"
command -v jq > /dev/null || fail "jq is not installed (needed to read hyperfine's JSON)"

work_dir=$(mktemp -d "${TMPDIR:-/tmp}/vcm_bench_estimate.XXXXXX")
trap 'rm -rf "$work_dir"' EXIT
cloud="$work_dir/icosahedron.ply"
"$cloud_tool" "$cloud" --count "$point_count" --seed "$seed" --noise "$noise"

# shellcheck source=bench/bench_common.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh"  # median

echo "vcm estimate end to end: $point_count points on the unit icosahedron (seed $seed, noise $noise)"
echo "program: $vcm_program ($(git rev-parse --short HEAD 2> /dev/null || echo 'unknown revision')), $(nproc) cores, threads: ${THREADS:-all (vcm default)}"
summary=()
for pair in $radius_pairs; do
  offset_radius=${pair%%:*}
  convolution_radius=${pair##*:}
  [[ "$pair" == *:* && -n "$offset_radius" && -n "$convolution_radius" ]] || fail "PAIRS: '$pair' is not R:r"
  for mode in $modes; do
    case "$mode" in
      normals-only) mode_arguments=(--normals-only) ;;
      full) mode_arguments=() ;;
      *) fail "MODES: '$mode' is neither normals-only nor full" ;;
    esac
    memory_log="$work_dir/time_${offset_radius}_${convolution_radius}_$mode.txt"
    timing_json="$work_dir/hyperfine_${offset_radius}_${convolution_radius}_$mode.json"
    : > "$memory_log"
    echo
    echo "== R = $offset_radius, r = $convolution_radius, output: $mode =="
    hyperfine --shell=none --warmup 1 --runs "$run_count" --export-json "$timing_json" \
      "/usr/bin/time -v -a -o $memory_log $vcm_program estimate $cloud -o $work_dir/out.ply --offset-radius $offset_radius --convolution-radius $convolution_radius ${mode_arguments[*]} ${thread_arguments[*]}"
    median_seconds=$(jq '.results[0].median' "$timing_json")
    min_seconds=$(jq '.results[0].min' "$timing_json")
    max_seconds=$(jq '.results[0].max' "$timing_json")
    # The warm-up run is logged too: keep the last RUNS peaks.
    median_peak_mib=$(grep 'Maximum resident set size' "$memory_log" | awk '{ print $NF }' | tail -n "$run_count" |
      median | awk '{ if ($1 == "n/a") print $1; else printf "%.1f", $1 / 1024 }')
    summary+=("$(printf '%8s %8s %13s %12.3f %10.3f %10.3f %20s %6s' "$offset_radius" "$convolution_radius" "$mode" \
      "$median_seconds" "$min_seconds" "$max_seconds" "$median_peak_mib" "$run_count")")
  done
done

echo
echo "== Summary: vcm estimate, $point_count points (wall s from hyperfine; peak = median of /usr/bin/time -v max RSS) =="
printf '%8s %8s %13s %12s %10s %10s %20s %6s\n' "R" "r" "output" "median s" "min s" "max s" "median peak MiB" "runs"
printf '%s\n' "${summary[@]}"
