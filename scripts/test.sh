#!/usr/bin/env bash
# Builds vcm (scripts/build.sh) and runs the whole test suite with CTest.
# The sanitizer build of the suite (scripts/sanitize.sh, build-asan/) and the readers' fuzz
# targets (scripts/fuzz.sh, build-fuzz/) are separate commands: they were not yet timed and checked
# end to end on a fresh clone inside CI's budget.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
