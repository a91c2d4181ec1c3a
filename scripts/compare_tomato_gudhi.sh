#!/usr/bin/env bash
# scripts/compare_tomato_gudhi.sh — vcm's ToMATo (persistence_clustering) against Gudhi's
# gudhi.clustering.Tomato on the same graphs and functions (scripts/compare_tomato_gudhi.py):
# random geometric graphs and the §8 geodesic distance of a sampled cube; exit 1 if a partition
# differs. Installs nothing (python3-gudhi, python3-numpy: scripts/install-deps.sh).
#
# Usage: scripts/compare_tomato_gudhi.sh [BUILD_DIR] [SEGMENTED_CLOUD MU ...]   (from the repository root)
#   BUILD_DIR        holds vcm and bench/segment_tool (default: build)
#   SEGMENTED_CLOUD  more `vcm segment` outputs to check, each with its Rips radius MU
set -euo pipefail
build_dir=${1:-build}
shift || true
fail() { echo "compare_tomato_gudhi.sh: $*" >&2; exit 2; }
[[ -x "$build_dir/vcm" ]] || fail "no vcm program in '$build_dir'"
[[ -x "$build_dir/bench/segment_tool" ]] || fail "no bench/segment_tool in '$build_dir' (build the segment_tool target)"
# The Debian packages live in the system interpreter; a python3 earlier on PATH (pyenv, venv) may lack them.
python=${PYTHON:-}
for candidate in python3 /usr/bin/python3; do
  [[ -n "$python" ]] && break
  "$candidate" -c "import gudhi.clustering.tomato, numpy" 2> /dev/null && python=$candidate
done
[[ -n "$python" ]] || fail "no python3 with gudhi and numpy (Debian: python3-gudhi python3-numpy; or set PYTHON)"
exec "$python" "$(dirname "$0")/compare_tomato_gudhi.py" "$build_dir" "$@"
