#!/usr/bin/env bash
# Builds the library, the CLI and the whole test suite with AddressSanitizer and
# UndefinedBehaviorSanitizer (-DVCM_SANITIZE=ON) in build-asan/, at -O2, and runs every test there
# with CTest. -O2, not the usual -O1: the suite is Eigen- and CGAL-heavy template code, which -O1
# leaves un-inlined — measured 30x the Release time per test at -O1 (VoronoiCovariance.
# MatchesReferenceOnSphere 142 s against 4.8 s), far beyond CI's budget; ASan still instruments
# every access at -O2, and -g1 with frame pointers keeps the stack traces readable. Any report fails the run: ASan aborts on its first error, and
# UBSAN_OPTIONS makes UBSan do the same. bench/ is left out (not part of the test suite).
#   VCM_JOBS  parallel compile jobs and tests (default: the number of cores)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${VCM_JOBS:-$(nproc)}"
# Leak checking stays on: the suite (TBB's worker pool, CGAL, GMP included) exits without
# reports, so nothing needs suppressing. gtest_discover_tests runs the test binary at build time,
# so the options are set before the build as well as before CTest.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
cmake -S . -B build-asan -DVCM_SANITIZE=ON -DVCM_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" >/dev/null
cmake --build build-asan -j"$jobs"
ctest --test-dir build-asan --output-on-failure -j"$jobs"
