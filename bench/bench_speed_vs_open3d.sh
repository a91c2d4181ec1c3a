#!/usr/bin/env bash
# bench/bench_speed_vs_open3d.sh — `vcm estimate` (full default output, and --normals-only) against
# Open3D's PCA normals on the same scan-like clouds, side by side: the figures of the speed goal
# (vcm at least as fast as Open3D with the full output, 1.5× faster with --normals-only, time per
# point flat in N, at most 300 bytes a point in core).
#
# Usage: bash bench/bench_speed_vs_open3d.sh [BUILD_DIR]        (run from anywhere)
#   BUILD_DIR   holds the `vcm` program [build]
# Environment (defaults in brackets):
#   SIZES       point counts ["100000 1000000 10000000"]
#   RUNS        alternations per size: full, normals-only, Open3D, in turn [3]
#   NOISE, SEED of `vcm sample icosahedron` [0.002 (about the sample spacing at 1M), 1]
#   PYTHON      a python3 with Debian's python3-open3d [/usr/bin/python3]
#   WORK_DIR    where the clouds and outputs go [a temporary folder, removed at the end]
#
# Each cloud is the unit icosahedron (`vcm sample icosahedron -n N --noise NOISE --seed SEED`)
# stripped to x y z (binary PLY of doubles, bench/bench_vs_open3d.py strip), so that both programs
# read the same bytes. vcm runs with its default radii (printed) on all cores; Open3D is
# bench/bench_vs_open3d.py: read, estimate_normals(KDTreeSearchParamKNN(30)) on all cores (OpenMP),
# write, timed whole as a process (Python's start included, ~0.4 s). Every run is timed by
# /usr/bin/time (wall seconds, maximum resident set size); a row gives the medians over RUNS, the
# ratios Open3D / vcm of those medians (above 1: vcm is faster), vcm's peak per point, and the
# medians of the cumulative stage times that vcm prints (Voronoi covariance; + convolution and
# eigen-analysis; + curvatures and features) for the full output. The 1-minute load average at
# the start of each size is printed: on a shared machine compare the ratios, measured side by side.
set -euo pipefail

build_dir=${1:-build}
vcm_program="$build_dir/vcm"
script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
open3d_script="$script_dir/bench_vs_open3d.py"
python=${PYTHON:-/usr/bin/python3}
sizes=${SIZES:-"100000 1000000 10000000"}
run_count=${RUNS:-3}
noise=${NOISE:-0.002}
seed=${SEED:-1}

fail() { echo "bench_speed_vs_open3d.sh: $*" >&2; exit 1; }
[[ -x "$vcm_program" ]] || fail "no vcm program at '$vcm_program' (build it, or pass BUILD_DIR)"
[[ -x /usr/bin/time ]] || fail "/usr/bin/time (GNU time, Debian package time) is not installed"
"$python" -c "import open3d" 2> /dev/null || fail "$python cannot import open3d (apt-get install python3-open3d)"
[[ "$run_count" =~ ^[1-9][0-9]*$ ]] || fail "RUNS must be a positive integer, got '$run_count'"

# shellcheck source=bench/bench_common.sh
source "$script_dir/bench_common.sh"
bench_work_dir vcm_speed

# seconds in the first vcm stderr line matching $2 ("... done (12.3 s...)")
stage_seconds() { grep -m1 "$2" "$1" | sed -E 's/.*done \(([0-9.]+) s.*/\1/'; }

echo "bench_speed_vs_open3d.sh: vcm $("$vcm_program" --version 2> /dev/null | head -n 1) at $(git -C "$script_dir/.." rev-parse --short HEAD 2> /dev/null || echo '?'), $(nproc) cores"
summary=()
for n in $sizes; do
  cloud="$work_dir/icosahedron_$n.ply"
  if [[ ! -f "$cloud" ]]; then
    "$vcm_program" sample icosahedron -n "$n" --noise "$noise" --seed "$seed" -o "$work_dir/sampled.ply" 2> /dev/null
    "$python" "$open3d_script" strip "$work_dir/sampled.ply" "$cloud"
    rm -f "$work_dir/sampled.ply"
  fi
  load=$(cut -d ' ' -f 1 /proc/loadavg)
  : > "$work_dir/full.txt"; : > "$work_dir/normals.txt"; : > "$work_dir/open3d.txt"; : > "$work_dir/stages.txt"
  for ((run = 1; run <= run_count; ++run)); do
    /usr/bin/time -f "%e %M" -o "$work_dir/time.txt" "$vcm_program" estimate "$cloud" -o "$work_dir/full.ply" 2> "$work_dir/full.log" \
      || fail "vcm estimate failed on $cloud: $(tail -n 3 "$work_dir/full.log")"
    cat "$work_dir/time.txt" >> "$work_dir/full.txt"
    echo "$(stage_seconds "$work_dir/full.log" "voronoi covariance done") $(stage_seconds "$work_dir/full.log" "convolution and eigen-analysis done") $(stage_seconds "$work_dir/full.log" "curvatures and features done")" >> "$work_dir/stages.txt"
    /usr/bin/time -f "%e %M" -o "$work_dir/time.txt" "$vcm_program" estimate "$cloud" -o "$work_dir/normals.ply" --normals-only 2> "$work_dir/normals.log" \
      || fail "vcm estimate --normals-only failed on $cloud: $(tail -n 3 "$work_dir/normals.log")"
    cat "$work_dir/time.txt" >> "$work_dir/normals.txt"
    /usr/bin/time -f "%e %M" -o "$work_dir/time.txt" "$python" "$open3d_script" "$cloud" "$work_dir/open3d.ply" 2> "$work_dir/open3d.log" \
      || fail "Open3D failed on $cloud: $(tail -n 3 "$work_dir/open3d.log")"
    cat "$work_dir/time.txt" >> "$work_dir/open3d.txt"
    echo "  N = $n, run $run: full $(cut -d ' ' -f 1 < <(tail -n 1 "$work_dir/full.txt")) s, normals-only $(cut -d ' ' -f 1 < <(tail -n 1 "$work_dir/normals.txt")) s, Open3D $(cut -d ' ' -f 1 < <(tail -n 1 "$work_dir/open3d.txt")) s" >&2
  done
  radii=$(grep -m1 "R = .*, r = " "$work_dir/full.log" | sed -E 's/.*R = ([0-9.e+-]+), r = ([0-9.e+-]+).*/R = r = \2/')
  full_s=$(cut -d ' ' -f 1 "$work_dir/full.txt" | median); full_kb=$(cut -d ' ' -f 2 "$work_dir/full.txt" | median)
  normals_s=$(cut -d ' ' -f 1 "$work_dir/normals.txt" | median); normals_kb=$(cut -d ' ' -f 2 "$work_dir/normals.txt" | median)
  open3d_s=$(cut -d ' ' -f 1 "$work_dir/open3d.txt" | median); open3d_kb=$(cut -d ' ' -f 2 "$work_dir/open3d.txt" | median)
  voronoi_s=$(cut -d ' ' -f 1 "$work_dir/stages.txt" | median); analysis_s=$(cut -d ' ' -f 2 "$work_dir/stages.txt" | median)
  features_s=$(cut -d ' ' -f 3 "$work_dir/stages.txt" | median)
  summary+=("$(awk -v n="$n" -v radii="$radii" -v fs="$full_s" -v fk="$full_kb" -v ns="$normals_s" -v nk="$normals_kb" \
    -v os="$open3d_s" -v ok="$open3d_kb" -v vs="$voronoi_s" -v as="$analysis_s" -v cs="$features_s" -v load="$load" -v runs="$run_count" 'BEGIN {
      printf "| %d | %s | %.2f | %.2f | %.2f | **%.2f** | **%.2f** | %.1f | %.0f / %.0f / %.0f | %s / %s / %s | %s | %s |",
        n, radii, fs, ns, os, os / fs, os / ns, fs / n * 1e6, fk * 1024 / n, nk * 1024 / n, ok * 1024 / n, vs, as, cs, runs, load }')")
done
echo
echo "| N | radii | vcm full s | vcm normals-only s | Open3D s | Open3D / full | Open3D / normals-only | full µs / point | peak bytes / point: full / normals-only / Open3D | full's stages, cumulative s: Voronoi / + convolution / + curvatures, features | runs | load |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
printf '%s\n' "${summary[@]}"
echo
echo "Goal: Open3D / full >= 1.0, Open3D / normals-only >= 1.5, full bytes / point <= 300 at 1M."
