#!/usr/bin/env bash
# Builds vcm (scripts/build.sh) and runs the whole test suite with CTest; then the same suite
# under AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh, build-asan/), and
# each reader's fuzz target for FUZZ_SECONDS seconds (scripts/fuzz.sh, build-fuzz/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash scripts/sanitize.sh
bash scripts/fuzz.sh
