#!/usr/bin/env bash
# Installs the dependencies (scripts/install-deps.sh) and builds vcm in build/ (Release): the
# library (build/libvcm.a), the program (build/vcm), the examples and, where pybind11 and the
# Python headers are found, the Python module (build/python; PYTHONPATH=build/python). Not the
# test suite (scripts/test.sh turns it on in the same build/) nor the benchmarks
# (-DVCM_BUILD_BENCH=ON, as scripts/experiments.sh does).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DVCM_BUILD_TESTS=OFF -DVCM_BUILD_BENCH=OFF >/dev/null
cmake --build build -j"$(nproc)"
