#!/usr/bin/env bash
# The test suite (README.md's second command; .ci/run runs exactly this):
#  1. builds vcm (scripts/build.sh, build/) and runs every test with CTest;
#  2. a libFuzzer target per reader (scripts/fuzz.sh, build-fuzz/, clang-14), FUZZ_SECONDS each
#     (default here 60, fixed libFuzzer seed): any finding fails.
#  VCM_QUICK=1          step 1 only (a quick local check)
#  VCM_SANITIZE_SUITE=1 then also the whole suite under ASan + UBSan (scripts/sanitize.sh,
#                       build-asan/); not in CI yet: its time on a fresh 2-core machine has not
#                       been measured end to end (README.md, "Robustness checks").
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
if [ "${VCM_QUICK:-0}" = 1 ]; then
  echo "[test] VCM_QUICK=1: fuzz run skipped"
  exit 0
fi
FUZZ_SECONDS="${FUZZ_SECONDS:-60}" bash scripts/fuzz.sh
if [ "${VCM_SANITIZE_SUITE:-0}" = 1 ]; then bash scripts/sanitize.sh; fi
