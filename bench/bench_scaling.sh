#!/usr/bin/env bash
# bench/bench_scaling.sh — the figures of docs/benchmarks.md: the time and peak memory per point of
# `vcm estimate` as users run it (default radii), against the point count N, the radii r and R and
# the thread count, beside Open3D's PCA normals and CGAL's compute_vcm.
#
# Usage: bench/bench_scaling.sh [BUILD_DIR]        (run from the repository root)
#   BUILD_DIR   a Release build with the benchmarks (-DVCM_BUILD_BENCH=ON) [build]
#
# Sections (SECTIONS, in this order):
#   size     `vcm estimate CLOUD -o OUT.ply` (full output) and/or with `--normals-only` (MODES),
#            default radii, for each shape of SHAPES and each N of SIZES (N >= BIG_SIZE only for
#            BIG_SHAPES, with BIG_RUNS runs); then the stages' cumulative times from vcm's stderr
#   radii    at N = RADII_SIZE on RADII_SHAPE, full output: the default (R = r = radius of ~50
#            samples), r = 2 and 4 times it (R stays the default), R = 3 and 10 times r (r the
#            default), and `--robust 30` (R = 2 r); each output then measured against the ground
#            truth by `vcm evaluate` (normal angle; edge points, alpha_1 and delta'_1 of §7.3.1)
#   threads  `--threads 1` against `--threads 2`, alternating, full output, same cloud
#   open3d   `vcm estimate --normals-only` against bench/bench_vs_open3d.py (Open3D's
#            estimate_normals, KDTreeSearchParamKNN(30)) on the same file, alternating, for each
#            N of OPEN3D_SIZES; the normals of both measured against the ground truth
#   cgal     BUILD_DIR/bench/bench_vs_cgal for each N of CGAL_SIZES, at vcm's default radii for that
#            N and at each pair of CGAL_PAIRS (one run each: its ratio is measured in one process)
#
# With every default the whole run takes over an hour on two busy cores (10M points alone about
# 15 minutes, the radii rows at 1M about half an hour); docs/benchmarks.md gives the lighter
# invocations its tables come from. At the end a summary repeats every table.
#
# Environment (defaults in brackets):
#   SECTIONS     ["size radii threads open3d cgal"]
#   SHAPES       `vcm sample` shapes for the size section ["icosahedron ellipsoid"]
#   SIZES        ["10000 100000 1000000 10000000"]
#   BIG_SIZE, BIG_SHAPES, BIG_RUNS   [5000000, "icosahedron", 1]
#   MODES        outputs of the size section, "full" and/or "normals-only" ["full normals-only"]
#   RUNS         timed runs per row (hyperfine) or alternations [3]
#   NOISE, SEED  of every cloud: `vcm sample --noise NOISE` (uniform in a ball, §7.3.1) [0.002, 1]
#   RADII_SIZE, RADII_SHAPE          [1000000, icosahedron]
#   OPEN3D_SIZES ["100000 1000000"]     PYTHON [/usr/bin/python3] (with python3-open3d)
#   CGAL_SIZES   ["100000 200000"]      CGAL_PAIRS extra R:r pairs ["0.2:0.1"]
#   RADII_RUNS, THREADS_RUNS         runs of the radii rows, alternations of the threads [RUNS]
#   MAX_LOAD     wait before each series while the 1-minute load average is above it [2.5]
#   LOAD_WAIT, WAIT_BUDGET           give up waiting after this many seconds for a series, and
#                in all, then measure anyway [180, 600]
#   WORK_DIR     where the clouds and outputs go [a temporary folder, removed at the end]
#   REVISION     the revision to print, for a build of another tree [git rev-parse --short HEAD,
#                "with local changes" when src/, include/ or apps/ differ from it]
#
# Every cloud is sampled by `vcm sample` with its ground truth, then stripped to x y z (binary PLY
# of doubles, bench_vs_open3d.py strip), so that vcm and Open3D read the same bytes and vcm's
# output carries no ground-truth columns. Each timed run is `/usr/bin/time -v vcm …` under
# hyperfine, without a warm-up (the cloud was just written and is in the page cache): hyperfine
# gives the wall time, /usr/bin/time -v the peak resident set size ("Maximum resident set size")
# and the user CPU; a row shows their medians. Time per point = median wall / N; bytes per point =
# median peak / N. The 1-minute load average when each series starts is printed beside it: on a
# shared machine compare rows measured side by side, and prefer the alternating sections' ratios.
set -euo pipefail

build_dir=${1:-build}
vcm_program="$build_dir/vcm"
cgal_program="$build_dir/bench/bench_vs_cgal"
script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
open3d_script="$script_dir/bench_vs_open3d.py"
python=${PYTHON:-/usr/bin/python3}
sections=${SECTIONS:-"size radii threads open3d cgal"}
shapes=${SHAPES:-"icosahedron ellipsoid"}
sizes=${SIZES:-"10000 100000 1000000 10000000"}
big_size=${BIG_SIZE:-5000000}
big_shapes=${BIG_SHAPES:-"icosahedron"}
big_runs=${BIG_RUNS:-1}
modes=${MODES:-"full normals-only"}
run_count=${RUNS:-3}
noise=${NOISE:-0.002}
seed=${SEED:-1}
radii_size=${RADII_SIZE:-1000000}
radii_shape=${RADII_SHAPE:-icosahedron}
open3d_sizes=${OPEN3D_SIZES:-"100000 1000000"}
cgal_sizes=${CGAL_SIZES:-"100000 200000"}
cgal_pairs=${CGAL_PAIRS:-"0.2:0.1"}
max_load=${MAX_LOAD:-2.5}
load_wait=${LOAD_WAIT:-180}
wait_budget=${WAIT_BUDGET:-600}
radii_runs=${RADII_RUNS:-$run_count}
threads_runs=${THREADS_RUNS:-$run_count}

fail() { echo "bench_scaling.sh: $*" >&2; exit 1; }
[[ -x "$vcm_program" ]] || fail "no vcm program at '$vcm_program' (pass a BUILD_DIR built with -DVCM_BUILD_BENCH=ON)"
command -v hyperfine > /dev/null || fail "hyperfine is not installed"
command -v jq > /dev/null || fail "jq is not installed (needed to read hyperfine's and vcm evaluate's JSON)"
[[ -x /usr/bin/time ]] || fail "/usr/bin/time (GNU time) is not installed"
"$python" -c "import open3d" 2> /dev/null || fail "$python cannot import open3d (apt-get install python3-open3d): it strips the clouds"
if [[ " $sections " == *" cgal "* ]]; then
  [[ -x "$cgal_program" ]] || fail "no bench_vs_cgal at '$cgal_program' (needs libcgal-dev and -DVCM_BUILD_BENCH=ON)"
fi

# shellcheck source=bench/bench_common.sh
source "$script_dir/bench_common.sh"
bench_work_dir vcm_bench_scaling

load1() { cut -d' ' -f1 /proc/loadavg; }

# Waits while the 1-minute load average is above MAX_LOAD, 60 s at a time, at most LOAD_WAIT
# seconds for the series and WAIT_BUDGET seconds in all (counted in WORK_DIR/waited, so that runs
# sharing a WORK_DIR share the budget); then sets series_load to the load the series starts at.
wait_for_load() {
  local waited=0 total
  total=$(cat "$work_dir/waited" 2> /dev/null || echo 0)
  while awk -v load="$(load1)" -v limit="$max_load" 'BEGIN { exit !(load > limit) }' &&
    ((waited < load_wait && total < wait_budget)); do
    echo "   (load $(load1) > $max_load: waiting 60 s)"
    sleep 60
    waited=$((waited + 60))
    total=$((total + 60))
    echo "$total" > "$work_dir/waited"
  done
  series_load=$(load1)
}

# measure NAME RUNS COMMAND...: RUNS timed runs of COMMAND under hyperfine and /usr/bin/time -v.
# Appends the wall times to NAME.walls and the time -v reports to NAME.time, the command's stderr
# to NAME.log (so that several calls with one NAME, e.g. alternating, pool their runs).
measure() {
  local name=$1 runs=$2
  shift 2
  local json="$work_dir/$name.$RANDOM.json"
  hyperfine --style basic --runs "$runs" --export-json "$json" \
    "/usr/bin/time -v -a -o $work_dir/$name.time $* 2>> $work_dir/$name.log" > /dev/null 2>&1 ||
    fail "failed: $* (see $work_dir/$name.log)"
  jq '.results[0].times[]' "$json" >> "$work_dir/$name.walls"
}

# Figures of a measured NAME: median wall s, median peak KiB, median user CPU s.
median_wall() { median < "$work_dir/$1.walls"; }
median_peak_kib() { grep 'Maximum resident set size' "$work_dir/$1.time" | awk '{ print $NF }' | median; }
median_user() { grep 'User time' "$work_dir/$1.time" | awk '{ print $NF }' | median; }
# The radii vcm printed (derived or given) in NAME.log: "r R".
radii_of() {
  local log="$work_dir/$1.log"
  local r R
  r=$(grep -o 'R = [0-9.e+-]*, r = [0-9.e+-]*' "$log" | tail -n 1 | sed 's/.*r = //')
  R=$(grep -o 'R = [0-9.e+-]*, r = [0-9.e+-]*' "$log" | tail -n 1 | sed 's/R = \([^,]*\),.*/\1/')
  echo "${r:-?} ${R:-?}"
}
# A row of figures: N, median s, µs per point, median peak MiB, bytes per point, user s.
figures() {
  local name=$1 count=$2
  local wall peak user
  wall=$(median_wall "$name")
  peak=$(median_peak_kib "$name")
  user=$(median_user "$name")
  awk -v n="$count" -v w="$wall" -v p="$peak" -v u="$user" \
    'BEGIN { printf "%9.3f | %8.2f | %9.1f | %6.0f | %7.2f", w, w / n * 1e6, p / 1024, p * 1024 / n, u }'
}

# cloud SHAPE N: samples SHAPE with N points (ground truth SHAPE_N_truth.ply, features
# SHAPE_N_edges.ply) and strips it to SHAPE_N.ply; prints that path. Reuses what exists.
cloud() {
  local shape=$1 count=$2
  local base="$work_dir/${shape}_$count"
  if [[ ! -f "$base.ply" ]]; then
    local feature_arguments=()
    [[ "$shape" == icosahedron ]] && feature_arguments=(--features "$base""_edges.ply")
    "$vcm_program" sample "$shape" -n "$count" --noise "$noise" --seed "$seed" -o "$base""_truth.ply" \
      "${feature_arguments[@]}" 2> /dev/null || fail "vcm sample $shape -n $count failed"
    "$python" "$open3d_script" strip "$base""_truth.ply" "$base.ply"
  fi
  echo "$base.ply"
}
drop_truth() { rm -f "$work_dir/${1}_$2_truth.ply"; }

# evaluate ESTIMATE SHAPE N: "normal mean | normal rms | alpha_1 | delta'_1" of ESTIMATE against the
# truth (degrees; alpha_1: detected edge points' directions against the true edges'; delta'_1: mean
# distance from the true edges to the nearest detected edge point, §7.3.1).
evaluate() {
  local estimate=$1 shape=$2 count=$3
  local base="$work_dir/${shape}_$count"
  local feature_arguments=()
  [[ -f "$base""_edges.ply" ]] && feature_arguments=(--features "$base""_edges.ply")
  "$vcm_program" evaluate "$estimate" "$base""_truth.ply" "${feature_arguments[@]}" --json "$work_dir/evaluate.json" \
    > /dev/null 2>&1 || fail "vcm evaluate $estimate failed"
  jq -r '[.normal_angle_degrees.mean, .normal_angle_degrees.rms,
          (if .detected_to_real == null then null else .detected_to_real.mean_angle_degrees end),
          (if .real_to_detected == null then null else .real_to_detected.mean_distance end)]
         | map(if . == null then "n/a" else tostring end) | join(" ")' "$work_dir/evaluate.json" |
    awk '{ for (i = 1; i <= NF; ++i) printf "%s%s", (i > 1 ? " | " : ""), ($i == "n/a" ? $i : sprintf("%.4g", $i)); print "" }'
}
# Median cumulative stage times of NAME's runs, from vcm's stderr: "VCM | convolution + eigen |
# curvatures + features | total" (s; "-" where the mode has no such stage).
stage_medians() {
  local log="$work_dir/$1.log" stage values out=()
  for stage in 'voronoi covariance done' 'convolution and eigen-analysis done' 'curvatures and features done' 's total)'; do
    if [[ $stage == 's total)' ]]; then
      values=$(grep -o '([0-9.]* s total)' "$log" | tr -d '(' | awk '{ print $1 }')
    else
      values=$(grep -o "$stage ([0-9.]* s)" "$log" | sed 's/.*(\([0-9.]*\) s)/\1/')
    fi
    if [[ -z "$values" ]]; then out+=("-"); else out+=("$(median <<< "$values")"); fi
  done
  local IFS='|'
  echo "${out[*]}" | sed 's/|/ | /g'
}
edge_counts() {  # "edge corner" from the last "curvatures and features done" line of NAME.log
  grep 'curvatures and features done' "$work_dir/$1.log" | tail -n 1 |
    sed -E 's/.*: ([0-9]+) edge, ([0-9]+) corner.*/\1 \2/'
}

if [[ -n "${REVISION:-}" ]]; then
  revision=$REVISION
else
  revision=$(git rev-parse --short HEAD 2> /dev/null || echo unknown)
  git diff --quiet HEAD -- src include apps 2> /dev/null || revision="$revision with local changes"
fi
echo "bench_scaling.sh: $vcm_program ($revision), $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo), $(uname -sr)"
"$vcm_program" --version 2> /dev/null | sed 's/^ */  /' || true
echo "clouds: vcm sample SHAPE -n N --noise $noise --seed $seed, stripped to x y z; runs per row: $run_count (N >= $big_size: $big_runs)"
summary=()
stages=()

if [[ " $sections " == *" size "* ]]; then
  summary+=("" "== vcm estimate against N (default radii) ==" \
    "shape | N | output | r = R | median s | µs/point | peak MiB | B/point | user s | load")
  for shape in $shapes; do
    for count in $sizes; do
      runs=$run_count
      if ((count >= big_size)); then
        [[ " $big_shapes " == *" $shape "* ]] || continue
        runs=$big_runs
      fi
      input=$(cloud "$shape" "$count")
      for mode in $modes; do
        mode_arguments=()
        [[ $mode == normals-only ]] && mode_arguments=(--normals-only)
        name="size_${shape}_${count}_$mode"
        wait_for_load
        echo "-- $shape N = $count $mode ($runs runs, load $series_load)"
        measure "$name" "$runs" "$vcm_program" estimate "$input" -o "$work_dir/out.ply" "${mode_arguments[@]}"
        read -r r R <<< "$(radii_of "$name")"
        row="$shape | $count | $mode | $r | $(figures "$name" "$count") | $series_load"
        echo "   $row"
        summary+=("$row")
        stages+=("$shape | $count | $mode | $(stage_medians "$name")")
      done
      ((count >= big_size)) && drop_truth "$shape" "$count"
    done
  done
  rm -f "$work_dir/out.ply"
  summary+=("" "== Stages (cumulative s, medians, from vcm's stderr) ==" \
    "shape | N | output | VCM done | convolution + eigen done | curvatures + features done | total" "${stages[@]}")
fi

if [[ " $sections " == *" radii "* ]]; then
  input=$(cloud "$radii_shape" "$radii_size")
  summary+=("" "== vcm estimate against r and R: $radii_shape, N = $radii_size, full output, $radii_runs run(s) per row ==" \
    "row | r | R | median s | µs/point | peak MiB | B/point | user s | edge | corner | normal mean ° | normal rms ° | alpha_1 ° | delta'_1 | load")
  # The default first: its radii give the others.
  radius_rows=("default" "r2" "r4" "R3" "R10" "robust")
  default_r=""
  for row_name in "${radius_rows[@]}"; do
    case $row_name in
      default) arguments=() ;;
      r2) arguments=(-r "$(awk -v r="$default_r" 'BEGIN { printf "%.6g", 2 * r }')") ;;
      r4) arguments=(-r "$(awk -v r="$default_r" 'BEGIN { printf "%.6g", 4 * r }')") ;;
      R3) arguments=(-r "$default_r" -R "$(awk -v r="$default_r" 'BEGIN { printf "%.6g", 3 * r }')") ;;
      R10) arguments=(-r "$default_r" -R "$(awk -v r="$default_r" 'BEGIN { printf "%.6g", 10 * r }')") ;;
      robust) arguments=(-r "$default_r" --robust 30) ;;
    esac
    name="radii_$row_name"
    wait_for_load
    echo "-- radii: $row_name (${arguments[*]:-default radii}; $radii_runs runs, load $series_load)"
    measure "$name" "$radii_runs" "$vcm_program" estimate "$input" -o "$work_dir/radii_out.ply" "${arguments[@]}"
    read -r r R <<< "$(radii_of "$name")"
    [[ $row_name == default ]] && default_r=$r
    read -r edges corners <<< "$(edge_counts "$name")"
    row="$row_name | $r | $R | $(figures "$name" "$radii_size") | $edges | $corners | $(evaluate "$work_dir/radii_out.ply" "$radii_shape" "$radii_size") | $series_load"
    echo "   $row"
    summary+=("$row")
  done
  rm -f "$work_dir/radii_out.ply"
fi

if [[ " $sections " == *" threads "* ]]; then
  input=$(cloud "$radii_shape" "$radii_size")
  wait_for_load
  echo "-- threads: 1 against 2, alternating, $threads_runs times (load $series_load)"
  for ((run = 0; run < threads_runs; ++run)); do
    for threads in 1 2; do
      measure "threads_$threads" 1 "$vcm_program" estimate "$input" -o "$work_dir/threads_out.ply" --threads "$threads"
    done
  done
  summary+=("" "== vcm estimate --threads 1 against 2: $radii_shape, N = $radii_size, full output, default radii, $threads_runs alternations (load $series_load at the start) ==" \
    "threads | median s | µs/point | peak MiB | B/point | user s")
  for threads in 1 2; do summary+=("$threads | $(figures "threads_$threads" "$radii_size")"); done
  summary+=("speed-up 1 -> 2 threads: $(awk -v a="$(median_wall threads_1)" -v b="$(median_wall threads_2)" 'BEGIN { printf "%.2f", a / b }')")
  rm -f "$work_dir/threads_out.ply"
fi

if [[ " $sections " == *" open3d "* ]]; then
  summary+=("" "== vcm estimate --normals-only against Open3D estimate_normals(KNN 30), icosahedron, alternating ==" \
    "N | vcm s | Open3D s | vcm/Open3D | Open3D normals stage s | vcm peak MiB | Open3D peak MiB | vcm normal mean/rms ° | Open3D normal mean/rms ° | load")
  for count in $open3d_sizes; do
    input=$(cloud icosahedron "$count")
    wait_for_load
    echo "-- open3d: N = $count, alternating, $run_count times (load $series_load)"
    for ((run = 0; run < run_count; ++run)); do
      measure "o3d_vcm_$count" 1 "$vcm_program" estimate "$input" -o "$work_dir/o3d_vcm.ply" --normals-only
      measure "o3d_open3d_$count" 1 "$python" "$open3d_script" "$input" "$work_dir/o3d_open3d.ply" --knn 30
    done
    vcm_wall=$(median_wall "o3d_vcm_$count")
    open3d_wall=$(median_wall "o3d_open3d_$count")
    open3d_stage=$(grep -o 'normals [0-9.]* s' "$work_dir/o3d_open3d_$count.log" | awk '{ print $2 }' | median)
    vcm_accuracy=$(evaluate "$work_dir/o3d_vcm.ply" icosahedron "$count" | cut -d'|' -f1-2 | tr -d ' ' | tr '|' '/')
    open3d_accuracy=$(evaluate "$work_dir/o3d_open3d.ply" icosahedron "$count" | cut -d'|' -f1-2 | tr -d ' ' | tr '|' '/')
    row=$(awk -v n="$count" -v a="$vcm_wall" -v b="$open3d_wall" -v s="$open3d_stage" \
      -v pa="$(median_peak_kib "o3d_vcm_$count")" -v pb="$(median_peak_kib "o3d_open3d_$count")" \
      'BEGIN { printf "%d | %.3f | %.3f | %.2f | %.3f | %.1f | %.1f", n, a, b, a / b, s, pa / 1024, pb / 1024 }')
    row="$row | $vcm_accuracy | $open3d_accuracy | $series_load"
    echo "   $row"
    summary+=("$row")
  done
  rm -f "$work_dir/o3d_vcm.ply" "$work_dir/o3d_open3d.ply"
fi

if [[ " $sections " == *" cgal "* ]]; then
  summary+=("" "== bench_vs_cgal (one process; vcm: compute_vcm + convolve + analyze on all cores, CGAL on one) ==")
  for count in $cgal_sizes; do
    # vcm's default radii for this N, from a --normals-only run on the same shape and noise.
    input=$(cloud icosahedron "$count")
    measure "cgal_radii_$count" 1 "$vcm_program" estimate "$input" -o "$work_dir/cgal_radii.ply" --normals-only
    read -r r R <<< "$(radii_of "cgal_radii_$count")"
    pairs="$R:$r"
    for pair in $cgal_pairs; do pairs="$pairs,$pair"; done
    wait_for_load
    echo "-- cgal: N = $count, pairs $pairs (load $series_load)"
    "$cgal_program" --sizes "$count" --pairs "$pairs" --noise "$noise" --seed "$seed" > "$work_dir/cgal_$count.txt"
    # The summary table is the program's last lines: its header, then one line per pair.
    pair_count=$(tr ',' '\n' <<< "$pairs" | wc -l)
    ((${#summary[@]} > 0)) && [[ "${summary[-1]}" == "== bench_vs_cgal"* ]] &&
      summary+=("$(tail -n $((pair_count + 1)) "$work_dir/cgal_$count.txt" | head -n 1)")
    while IFS= read -r line; do summary+=("$line   (load $series_load)"); done < <(tail -n "$pair_count" "$work_dir/cgal_$count.txt")
  done
  rm -f "$work_dir/cgal_radii.ply"
fi

echo
echo "== Summary ($revision, $(date -u '+%Y-%m-%d %H:%M UTC')) =="
printf '%s\n' "${summary[@]}"
