#!/usr/bin/env bash
# The whole test suite (README.md's second command; .ci/run runs exactly this):
#  1. builds vcm (scripts/build.sh, build/) and runs every test with CTest;
#  2. a libFuzzer target per reader (scripts/fuzz.sh, build-fuzz/, clang-14), FUZZ_SECONDS each
#     (default here 60, fixed libFuzzer seed): any finding fails;
#  3. the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh,
#     build-asan/, -O2): any report fails. Measured here: 217 tests in 464 s with -j2.
#  VCM_QUICK=1  step 1 only (a quick local check; CI runs all three)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
if [ "${VCM_QUICK:-0}" = 1 ]; then
  echo "[test] VCM_QUICK=1: fuzz and sanitizer runs skipped"
  exit 0
fi
FUZZ_SECONDS="${FUZZ_SECONDS:-60}" bash scripts/fuzz.sh
bash scripts/sanitize.sh
