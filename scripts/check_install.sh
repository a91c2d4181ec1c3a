#!/usr/bin/env bash
# scripts/check_install.sh [BUILD_DIR] — the installed package, used from outside the tree (run by
# scripts/test.sh after CTest; BUILD_DIR defaults to build/, already built):
#  1. `cmake --install BUILD_DIR --prefix TMP` into a temporary prefix, and a check that no path
#     of the source or build tree leaked into the installed CMake package or pkg-config file;
#  2. tests/consumer (find_package(vcm), vcm::vcm) configured with -DCMAKE_PREFIX_PATH=TMP, built
#     and run (it exits non-zero unless the normals of a sampled sphere are radial);
#  3. the same main.cpp compiled with `g++ ... $(pkg-config --cflags --libs vcm)` and run;
#  4. the installed program: TMP/bin/vcm on a sampled sphere;
#  5. the installed Python module, if BUILD_DIR built one: `import vcm` with PYTHONPATH set to the
#     installed directory only (/usr/bin/python3).
# Exits non-zero at the first failure. Everything is removed at the end.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
cxx="${CXX:-g++}"
python="${PYTHON:-/usr/bin/python3}"
[[ -f "$build/CMakeCache.txt" ]] || { echo "check_install.sh: $build is not a configured build folder" >&2; exit 2; }
work="$(mktemp -d "${TMPDIR:-/tmp}/vcm-check-install.XXXXXX")"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
say() { echo "[install] $*"; }
fail() { echo "[install] FAILED: $*" >&2; exit 1; }
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }

# 1. Install.
cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log" >&2; fail "cmake --install"; }
libdir="$(cache CMAKE_INSTALL_LIBDIR)"; libdir="${libdir:-lib}"
for f in "$prefix/include/vcm/types.h" "$prefix/bin/vcm" "$prefix/$libdir/cmake/vcm/vcmConfig.cmake" \
         "$prefix/$libdir/cmake/vcm/vcmConfigVersion.cmake" "$prefix/$libdir/cmake/vcm/vcmTargets.cmake" \
         "$prefix/$libdir/pkgconfig/vcm.pc"; do
  [[ -e "$f" ]] || fail "not installed: ${f#"$prefix"/}"
done
library=""
for candidate in libvcm.a libvcm.so; do [[ -e "$prefix/$libdir/$candidate" ]] && library=$candidate; done
[[ -n "$library" ]] || fail "neither libvcm.a nor libvcm.so in $libdir"
if grep -rlF -e "$root" -e "$build" "$prefix/$libdir/cmake/vcm" "$prefix/$libdir/pkgconfig" >"$work/leaks"; then
  fail "build-tree paths in the installed package: $(tr '\n' ' ' <"$work/leaks")"
fi
say "installed $library, bin/vcm, include/vcm, $libdir/cmake/vcm, $libdir/pkgconfig/vcm.pc into a temporary prefix"

# 2. CMake consumer.
cmake -S "$root/tests/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_COMPILER="$cxx" >"$work/consumer.log" 2>&1 || { cat "$work/consumer.log" >&2; fail "configuring tests/consumer"; }
cmake --build "$work/consumer" >>"$work/consumer.log" 2>&1 || { cat "$work/consumer.log" >&2; fail "building tests/consumer"; }
"$work/consumer/app" || fail "tests/consumer (CMake, vcm::vcm)"
say "tests/consumer with find_package(vcm) and vcm::vcm: built and passed"

# 3. pkg-config.
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
flags="$(pkg-config --cflags --libs vcm)" || fail "pkg-config --cflags --libs vcm"
say "pkg-config --cflags --libs vcm: ${flags//$prefix/PREFIX}"
# shellcheck disable=SC2086  # the flags are words
"$cxx" -O2 "$root/tests/consumer/main.cpp" $flags -o "$work/app-pkg-config" || fail "compiling main.cpp with pkg-config's flags"
LD_LIBRARY_PATH="$prefix/$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$work/app-pkg-config" \
  || fail "tests/consumer/main.cpp built with pkg-config"
say "tests/consumer/main.cpp with pkg-config: built and passed"

# 4. The installed program.
"$prefix/bin/vcm" sample sphere -n 2000 -o "$work/sphere.csv" >/dev/null 2>&1 || fail "installed vcm sample"
"$prefix/bin/vcm" estimate "$work/sphere.csv" -o "$work/sphere_estimates.csv" >/dev/null 2>&1 || fail "installed vcm estimate"
[[ "$(wc -l <"$work/sphere_estimates.csv")" -eq 2001 ]] || fail "installed vcm estimate wrote $(wc -l <"$work/sphere_estimates.csv") lines, not a header and 2000 rows"
say "installed bin/vcm: sample + estimate ran"

# 5. The Python module.
if [[ "$(cache VCM_BUILD_PYTHON)" != ON || ! -f "$root/python/CMakeLists.txt" ]]; then
  say "no Python module in this build (VCM_BUILD_PYTHON=$(cache VCM_BUILD_PYTHON), python/CMakeLists.txt $([[ -f "$root/python/CMakeLists.txt" ]] && echo present || echo absent)): skipped"
  exit 0
fi
site="$(cache VCM_PYTHON_INSTALL_DIR)"
[[ "$site" == /* ]] || site="$prefix/$site"
compgen -G "$site/vcm*.so" >/dev/null || fail "the Python module is not in the installed ${site#"$prefix"/} (install(TARGETS vcm_python DESTINATION \${VCM_PYTHON_INSTALL_DIR}))"
where="$(cd "$work" && PYTHONPATH="$site" "$python" -c "import vcm; print(vcm.__file__)")" || fail "import vcm (PYTHONPATH=${site#"$prefix"/})"
[[ "$where" == "$site"/* ]] || fail "import vcm found $where, not the installed module"
say "python: import vcm from the installed ${site#"$prefix"/}: ok"
