#!/usr/bin/env bash
# The whole test suite (README.md's second command; .ci/run runs exactly this):
#  1. builds vcm and its test suite in build/ (Release; the same build/ as scripts/build.sh, with
#     -DVCM_BUILD_TESTS=ON; bench/ is not built, no test runs it) and runs every test with CTest,
#     then installs build/ into a temporary prefix and builds and runs a project that uses it
#     (scripts/check_install.sh: CMake's find_package(vcm), pkg-config, the Python module);
#  2. a libFuzzer target per reader (scripts/fuzz.sh, build-fuzz/, clang-14), FUZZ_SECONDS each
#     (default here 60, fixed libFuzzer seed): any finding fails;
#  3. the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh,
#     build-asan/, -O2): any report fails. Measured here: 217 tests in 464 s with -j2.
#  VCM_QUICK=1  step 1 only (a quick local check; CI runs all three)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DVCM_BUILD_TESTS=ON -DVCM_BUILD_BENCH=OFF >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash scripts/check_install.sh build
if [ "${VCM_QUICK:-0}" = 1 ]; then
  echo "[test] VCM_QUICK=1: fuzz and sanitizer runs skipped"
  exit 0
fi
FUZZ_SECONDS="${FUZZ_SECONDS:-60}" bash scripts/fuzz.sh
bash scripts/sanitize.sh
