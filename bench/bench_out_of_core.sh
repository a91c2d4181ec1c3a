#!/bin/bash
# bench/bench_out_of_core.sh — time per point and peak memory of `vcm estimate` from 1M to 100M
# points of the same LiDAR-like scene (bench/make_scene.py: 100 m blocks of 1M points, terrain,
# buildings, trees, 1 cm noise, UTM-like coordinates), with the default options and radii:
#   1M in core (the baseline, median of 3) and out of core (--out-of-core --max-memory 4G, median of 3);
#   each larger size under --max-memory 4G (out of core once the cloud's ~430 B a point exceed it),
#   in core where ~1,000 B a point fit 80% of the available memory, and with `mpirun -np 2`
#   --threads 1 --max-memory 4G (each process streams the input and keeps only its own tiles;
#   the peak is the largest process's) when the program has MPI.
# Prints per run: wall time, time per point and its ratio to the 1M in-core run, peak resident
# memory (/usr/bin/time), tiles and points processed per point owned (the halo's overhead).
#
#   bash bench/bench_out_of_core.sh BUILD_DIR WORK_DIR [SIZES...]   (default sizes: 10000000 100000000)
#
# WORK_DIR needs about 460 bytes a point of the largest size free (the scene 24, the output 188,
# the run's temporary files up to ~240). 100M points take ~40 minutes on 2 cores.
set -euo pipefail
build=${1:?usage: bench_out_of_core.sh BUILD_DIR WORK_DIR [SIZES...]}
work=${2:?usage: bench_out_of_core.sh BUILD_DIR WORK_DIR [SIZES...]}
shift 2
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000000 100000000)
vcm=$(realpath "$build/vcm")
here=$(dirname "$(realpath "$0")")
mkdir -p "$work"
cd "$work"

# run NAME POINTS ARGS...: one timed run; prints its row and leaves seconds in $seconds.
run() {
  local name=$1 points=$2
  shift 2
  /usr/bin/time -f "time %e %M" $launcher "$vcm" estimate "$@" 2> log.txt
  local wall peak tiles overhead
  wall=$(awk '/^time /{print $2}' log.txt)
  peak=$(awk '/^time /{printf "%.0f", $3 / 1024}' log.txt)
  tiles=$(sed -n 's/^\[vcm\] \([0-9]* processes: \)\{0,1\}\([0-9]*\) tiles[ ,(].*/\2/p' log.txt | tail -1)
  overhead=$(sed -n 's/.*), \([0-9.]*\) points processed per point owned.*/\1/p' log.txt | tail -1)
  seconds=$wall
  printf "%-34s %11d %9.2f %8.2f %8.2f %9s %6s %8s\n" "$name" "$points" "$wall" \
    "$(echo "$wall * 1000000 / $points" | bc -l)" "$(echo "($wall * 1000000 / $points) / $baseline" | bc -l)" \
    "$peak" "${tiles:-1}" "${overhead:-1.00}"
}

launcher=""
mpi=""
if "$vcm" --version | grep -q "MPI: Open MPI" && command -v mpirun >/dev/null; then
  mpi="mpirun --allow-run-as-root --oversubscribe -np 2"
fi
available_kib=$(awk '/^MemAvailable:/{print $2}' /proc/meminfo)

median() { printf "%s\n" "$@" | sort -g | sed -n "$(( ($# + 1) / 2 ))p"; }

echo "vcm: $("$vcm" --version | head -1); $(nproc) cores; $(date -u +%Y-%m-%d)"
[ -f scene_1000000.ply ] || /usr/bin/python3 "$here/make_scene.py" 1000000 scene_1000000.ply
printf "%-34s %11s %9s %8s %8s %9s %6s %8s\n" run points "wall s" "us/pt" "x 1M" "peak MiB" tiles halo
baseline=1  # seconds for 1M points: until the 1M in-core median is known, the ratio column is us/pt
times=()
for k in 1 2 3; do
  run "1M in core (run $k)" 1000000 scene_1000000.ply -o out.ply
  times+=("$seconds")
done
baseline=$(median "${times[@]}")
echo "1M in core, median of 3: $baseline s (the baseline of the ratio column)"
times=()
for k in 1 2 3; do
  run "1M --out-of-core --max-memory 4G" 1000000 scene_1000000.ply -o out.ply --out-of-core --max-memory 4G
  times+=("$seconds")
done
echo "1M out of core, median of 3: $(median "${times[@]}") s"
rm -f out.ply scene_1000000.ply
for n in "${sizes[@]}"; do
  /usr/bin/python3 "$here/make_scene.py" "$n" "scene_$n.ply"
  run "$n --max-memory 4G" "$n" "scene_$n.ply" -o out.ply --max-memory 4G || { cat log.txt; exit 1; }
  grep -E "^\[vcm\] memory:" log.txt | sed 's/^/    /'
  if [ -n "$mpi" ]; then
    launcher=$mpi
    run "$n np 2 --threads 1 --max-memory 4G" "$n" "scene_$n.ply" -o out.ply --threads 1 --max-memory 4G || { cat log.txt; exit 1; }
    launcher=""
  fi
  if [ $((n / 1024 * 1000)) -lt $((available_kib * 8 / 10)) ]; then
    run "$n in core" "$n" "scene_$n.ply" -o out.ply || { cat log.txt; exit 1; }
  fi
  rm -f out.ply "scene_$n.ply"
done
