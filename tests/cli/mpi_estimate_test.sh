#!/usr/bin/env bash
# tests/cli/mpi_estimate_test.sh — `mpirun -np K vcm estimate` against one process (CTest test
# mpi_estimate, registered by tests/CMakeLists.txt when the program has MPI and mpiexec is found).
#   In:  VCM (the program), MPIEXEC (mpirun or mpiexec), a scratch folder.
#   Out: exit 0 when
#   - np 2 and np 3 with --tile-points write the same bytes as one process with that tile size
#     (cmp; the tiles and their estimates are the same, docs/scale.md);
#   - np 2 without --tile-points, on a cloud that fits the default tile, writes the one-process
#     in-core bytes;
#   - np 2 and np 3 streamed (--out-of-core: each process buckets and estimates only its own tiles,
#     process 0 merges) write the same bytes as one process --out-of-core with that tile size;
#   - a missing input makes every rank exit 2, says so once, and leaves no output file;
#   - SIGTERM to one rank of a streamed run makes every rank exit 130, and leaves no output and no
#     temporary folder;
#   - a command other than estimate is refused with exit 1.
# The one-process tiled output is itself within 1e-9 of the in-core one (tests/pipeline/
# tiles_test.cpp, tests/cli/estimate_command_test.cpp). About 10 s on two busy cores.
set -euo pipefail
VCM="$1" MPIEXEC="$2" SCRATCH="$3"
rm -rf "$SCRATCH" && mkdir -p "$SCRATCH" && cd "$SCRATCH"

# Open MPI refuses root (CI runs as root) and more ranks than cores without these; MPICH has neither.
launcher=("$MPIEXEC")
if "$MPIEXEC" --version 2>&1 | grep -qiE "open.?mpi|openrte"; then launcher+=(--allow-run-as-root --oversubscribe); fi
fail() { echo "FAIL: $*" >&2; exit 1; }

"$VCM" sample cube -n 6000 --noise 0.01 -o cube.ply 2>/dev/null
"$VCM" estimate cube.ply -o one_process.ply --tile-points 2000 --threads 1 2>/dev/null
for processes in 2 3; do
  "${launcher[@]}" -np "$processes" "$VCM" estimate cube.ply -o "np$processes.ply" --tile-points 2000 --threads 1 \
      2>"np$processes.log" || fail "np $processes exited $?: $(cat "np$processes.log")"
  grep -q "\[vcm\] $processes processes: " "np$processes.log" || fail "np $processes: no deal line: $(cat "np$processes.log")"
  [ "$(grep -c '^\[vcm\] wrote ' "np$processes.log")" = 1 ] || fail "np $processes: not one 'wrote' line (rank 0 alone prints)"
  cmp one_process.ply "np$processes.ply" || fail "np $processes differs from one process with --tile-points 2000"
  echo "np $processes: same bytes as one process with --tile-points 2000"
done

"$VCM" estimate cube.ply -o one_streamed.ply --out-of-core --tile-points 2000 --threads 1 2>/dev/null
for processes in 2 3; do
  "${launcher[@]}" -np "$processes" "$VCM" estimate cube.ply -o "streamed$processes.ply" --out-of-core --tile-points 2000 \
      --threads 1 2>"streamed$processes.log" || fail "streamed np $processes exited $?: $(cat "streamed$processes.log")"
  grep -q "\[vcm\] $processes processes: 4 tiles (2 in process 0)" "streamed$processes.log" ||
    fail "streamed np $processes: not the deal of 4 tiles: $(cat "streamed$processes.log")"
  cmp one_streamed.ply "streamed$processes.ply" || fail "streamed np $processes differs from one process --out-of-core"
  ls -d vcm-tmp-* >/dev/null 2>&1 && fail "streamed np $processes: a temporary folder was left"
  echo "streamed np $processes: same bytes as one process --out-of-core --tile-points 2000"
done

"$VCM" estimate cube.ply -o in_core.ply --threads 1 2>/dev/null
"${launcher[@]}" -np 2 "$VCM" estimate cube.ply -o default_tiles.ply --threads 1 2>default_tiles.log ||
  fail "np 2 without --tile-points: $(cat default_tiles.log)"
cmp in_core.ply default_tiles.ply || fail "np 2 on a cloud of one default tile differs from one process in core"
echo "np 2, default tile size (one tile): same bytes as one process in core"

# Each rank's own exit code, through a shell around it (mpirun reports only the first one's).
rank_variable='${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-0}}'
"${launcher[@]}" -np 3 sh -c "\"$VCM\" estimate missing.ply -o missing_out.ply 2>>missing.log; echo \"rank $rank_variable \$?\" >>codes.txt"
[ "$(sort codes.txt)" = $'rank 0 2\nrank 1 2\nrank 2 2' ] || fail "missing input: exit codes $(sort codes.txt | tr '\n' ' ')"
[ "$(grep -c '^vcm: ' missing.log)" = 1 ] || fail "missing input: not one message: $(cat missing.log)"
ls missing_out.ply* >/dev/null 2>&1 && fail "missing input: an output file was left"
echo "missing input under np 3: every rank exits 2, one message, no output"

# One rank of a streamed run stopped by SIGTERM once the tiles are dealt: all stop, nothing left.
"$VCM" sample cube -n 200000 --noise 0.01 -o big.ply 2>/dev/null
"${launcher[@]}" -np 2 sh -c "\"$VCM\" estimate big.ply -o big_out.ply --out-of-core --tile-points 50000 --threads 1 2>>stopped.log; echo \"rank $rank_variable \$?\" >>stopped_codes.txt" &
launched=$!
for _ in $(seq 600); do grep -q " processes: " stopped.log 2>/dev/null && break; sleep 0.1; done
victim=$(pgrep -f "^$VCM estimate big.ply" | tail -1)
[ -n "$victim" ] || fail "streamed run: no rank to stop (finished already?): $(cat stopped.log)"
kill -TERM "$victim"
wait "$launched" || true
[ "$(sort stopped_codes.txt)" = $'rank 0 130\nrank 1 130' ] || fail "one rank stopped: exit codes $(sort stopped_codes.txt | tr '\n' ' ')"
ls big_out.ply* >/dev/null 2>&1 && fail "one rank stopped: an output file was left"
ls -d vcm-tmp-* >/dev/null 2>&1 && fail "one rank stopped: a temporary folder was left"
echo "streamed np 2, one rank stopped: both exit 130, no output, no temporary folder"

set +e
"${launcher[@]}" -np 2 "$VCM" sample cube -n 100 -o sampled.ply >refused.log 2>&1
refused=$?
set -e
[ "$refused" = 1 ] || fail "vcm sample under np 2 exited $refused, not 1: $(cat refused.log)"
grep -q "only vcm estimate runs across processes" refused.log || fail "vcm sample under np 2: $(cat refused.log)"
echo "vcm sample under np 2: refused with exit 1"
