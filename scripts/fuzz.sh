#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (build-fuzz/, a CMake project apart from the
# main g++ build) and runs each one for FUZZ_SECONDS (default 30) seconds, starting from the seed
# corpus in fuzz/corpus/<format>/. New inputs go to build-fuzz/corpus/<format>/ (the seeds in the
# repository are only read); a finding is saved as build-fuzz/findings/<format>-crash-... and
# fails the script. Replay one with: build-fuzz/fuzz_read_<format> FILE
#   FUZZ_SECONDS   seconds per target (default 30)
#   FUZZ_TARGETS   formats to run (default "ply xyz csv off pcd las")
#   FUZZ_JOBS      targets run side by side (default: the number of cores, at most 4)
#   FUZZ_SEED      libFuzzer's -seed (default 1: the same run sequence every time, so a CI
#                  failure can be replayed; 0 lets libFuzzer pick one)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-30}"
seed="${FUZZ_SEED:-1}"
targets="${FUZZ_TARGETS:-ply xyz csv off pcd las}"
jobs="${FUZZ_JOBS:-$(nproc)}"
[ "$jobs" -gt 4 ] && jobs=4
clang="$(command -v clang++-14 || command -v clang++ || true)"
if [ -z "$clang" ]; then
  echo "[fuzz] clang++ not found: run scripts/install-deps.sh (clang-14, libclang-rt-14-dev)" >&2
  exit 1
fi

cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER="$clang" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j"$(nproc)" >/dev/null
mkdir -p build-fuzz/findings

run_target() {
  local format="$1"
  local dictionary=()
  [ -f "fuzz/$format.dict" ] && dictionary=(-dict="fuzz/$format.dict")
  mkdir -p "build-fuzz/corpus/$format"
  # -timeout: one input over 10 s is a hang; -rss_limit_mb: memory past 2 GiB is a finding.
  if build-fuzz/"fuzz_read_$format" "build-fuzz/corpus/$format" "fuzz/corpus/$format" "${dictionary[@]}" \
       -max_total_time="$seconds" -seed="$seed" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="build-fuzz/findings/$format-" >"build-fuzz/$format.log" 2>&1; then
    echo "[fuzz] $format: no finding in ${seconds} s ($(grep -o 'stat::number_of_executed_units: *[0-9]*' "build-fuzz/$format.log" | grep -o '[0-9]*$') runs)"
  else
    echo "[fuzz] $format: FINDING (build-fuzz/$format.log, build-fuzz/findings/):" >&2
    grep -m 12 -E 'ERROR|SUMMARY|runtime error|Test unit written|deadly signal|timeout|out-of-memory' "build-fuzz/$format.log" >&2 || tail -20 "build-fuzz/$format.log" >&2
    return 1
  fi
}

echo "[fuzz] ${seconds} s per target, ${jobs} at a time: ${targets}"
status=0
pids=()
for format in $targets; do
  run_target "$format" &
  pids+=($!)
  if [ "${#pids[@]}" -ge "$jobs" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
exit "$status"
