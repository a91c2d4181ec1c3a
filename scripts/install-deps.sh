#!/usr/bin/env bash
# Installs vcm's build and test dependencies from Debian 12 packages (as root, or through sudo).
set -euo pipefail
# clang-14 and libclang-rt-14-dev: only for the libFuzzer targets of fuzz/ (scripts/fuzz.sh); the
# main build and the sanitizer build (scripts/sanitize.sh) use g++. python3-gudhi and
# python3-matplotlib: only for scripts/compare_tomato_gudhi.sh and the segmentation plots;
# python3-scipy: only for scripts/experiments (Table 2's α1 breakdown). pybind11-dev and
# python3-dev: the Python module (python/); python3-numpy and python3-pytest: its test suite.
# libopenmpi-dev and openmpi-bin: `mpirun -np K vcm estimate` (docs/scale.md) and its test; vcm
# builds and runs in one process without them.
packages=(build-essential cmake pkg-config libeigen3-dev libnanoflann-dev libtbb-dev libcgal-dev
          libgmp-dev libmpfr-dev libcli11-dev libgtest-dev libbenchmark-dev hyperfine time
          clang-14 libclang-rt-14-dev python3-gudhi python3-matplotlib python3-scipy
          pybind11-dev python3-dev python3-numpy python3-pytest libopenmpi-dev openmpi-bin)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "[setup] all Debian packages present"
  exit 0
fi
run_as_root=()
[ "$(id -u)" -eq 0 ] || run_as_root=(sudo)
echo "[setup] installing: ${missing[*]}"
"${run_as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${run_as_root[@]}" apt-get install -y -qq "${missing[@]}" >/dev/null
