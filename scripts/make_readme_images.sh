#!/usr/bin/env bash
# scripts/make_readme_images.sh — the README's pictures, docs/images/*.png, from a fresh build.
#
# In: a build folder holding the vcm program (default build/, as scripts/build.sh makes it),
# examples/data/{fandisk,kitten}.xyz and the "Accuracy on analytic surfaces" table of
# docs/benchmarks.md. Out: docs/images/fandisk_features.png, kitten_curvature.png,
# fandisk_segments.png, fandisk_normals.png (vcm estimate / segment, then vcm render) and
# accuracy_vs_noise.png (the table's normal errors, drawn with Debian's python3-matplotlib).
# Each command is printed before it runs; docs/render.md lists them with their pictures. Takes
# about 10 s on 2 cores. The intermediate clouds go to a temporary folder that is removed.
#
# Usage: bash scripts/make_readme_images.sh [BUILD_DIR]
set -euo pipefail

cd "$(dirname "$0")/.."
build=${1:-build}
vcm="$build/vcm"
if [[ ! -x "$vcm" ]]; then
  echo "make_readme_images.sh: no program $vcm; build it first (bash scripts/build.sh), or pass the build folder" >&2
  exit 1
fi
images=docs/images
mkdir -p "$images"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() {
  echo "+ $*" | sed "s|$work/||g"
  "$@"
}

# 800 x 600 pictures; fandisk seen from its detailed side (y is its up axis), the kitten from
# the front (y up as well).
size=(--width 800 --height 600)
fandisk_view=(--view 1,-0.8,0.6 --up 0,1,0 --zoom 1.3)
kitten_view=(--view 0.6,0.3,1 --up 0,1,0 --zoom 1.15)

# 1. Sharp edges and corners of a CAD part.
run "$vcm" estimate examples/data/fandisk.xyz -o "$work/fandisk_estimates.ply"
run "$vcm" render "$work/fandisk_estimates.ply" -o "$images/fandisk_features.png" --color features "${size[@]}" "${fandisk_view[@]}"

# 2. Curvature of a smooth scan.
run "$vcm" estimate examples/data/kitten.xyz -o "$work/kitten.ply"
run "$vcm" render "$work/kitten.ply" -o "$images/kitten_curvature.png" --color mean_abs_curvature "${size[@]}" "${kitten_view[@]}"

# 3. Segmentation into smooth patches (§8). The default threshold, from the largest gap of the
# persistence diagram, keeps 4 patches on this cloud; 0.03 keeps the 11 main faces.
run "$vcm" segment examples/data/fandisk.xyz -o "$work/fandisk_segments.ply" --persistence 0.03
run "$vcm" render "$work/fandisk_segments.ply" -o "$images/fandisk_segments.png" --color label "${size[@]}" "${fandisk_view[@]}"

# 4. Normals: Lambert shading by the estimated normals, and a hedgehog of them.
run "$vcm" render "$work/fandisk_estimates.ply" -o "$images/fandisk_normals.png" --normals hedgehog "${size[@]}" "${fandisk_view[@]}"

# 5. Normal error against noise, vcm beside Open3D's PCA and CGAL's jet fitting, from the table.
echo "+ /usr/bin/python3 (matplotlib): docs/benchmarks.md 'Accuracy on analytic surfaces' -> $images/accuracy_vs_noise.png"
/usr/bin/python3 - docs/benchmarks.md "$images/accuracy_vs_noise.png" <<'PYTHON'
"""Reads the table whose header names the columns σ, r, vcm normals, PCA normals and jet normals
in the section "Accuracy on analytic surfaces" of docs/benchmarks.md, and draws the normal RMS
error (degrees) against σ, one panel per r."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

markdown_path, png_path = sys.argv[1], sys.argv[2]
# The text outside ``` fences, where a '#' line is a heading, not a shell comment.
lines, fenced = [], False
for line in open(markdown_path, encoding="utf-8").read().splitlines():
    if line.startswith("```"):
        fenced = not fenced
    elif not fenced:
        lines.append(line)
start = next((k for k, line in enumerate(lines) if line.startswith("#") and "Accuracy on analytic surfaces" in line), None)
if start is None:
    sys.exit(f"{markdown_path}: no section 'Accuracy on analytic surfaces'")


def cells(line):
    return [cell.strip().replace("**", "") for cell in line.strip().strip("|").split("|")]


wanted = ["σ", "r", "vcm normals", "PCA normals", "jet normals"]
rows, columns = [], None
for line in lines[start + 1:]:
    if line.startswith("#"):
        break
    if not line.startswith("|"):
        if columns is not None and rows:
            break  # the table ended
        continue
    if columns is None:
        if all(name in cells(line) for name in wanted):
            columns = [cells(line).index(name) for name in wanted]
        continue
    values = cells(line)
    if set(values[0]) <= set("-: "):
        continue  # the |---| row
    rows.append([float(values[index]) for index in columns])
if not rows:
    sys.exit(f"{markdown_path}: no table with the columns {', '.join(wanted)} under 'Accuracy on analytic surfaces'")

radii = sorted({row[1] for row in rows}, reverse=True)
figure, axes = plt.subplots(1, len(radii), figsize=(8, 6), dpi=100, sharey=True, squeeze=False)
styles = [("vcm", 2, "#1f5fbf", "o"), ("Open3D PCA", 3, "#e08a00", "s"), ("CGAL jet", 4, "#2e9e44", "^")]
for axis, radius in zip(axes[0], radii):
    chosen = sorted((row for row in rows if row[1] == radius), key=lambda row: row[0])
    sigmas = [row[0] for row in chosen]
    for label, index, color, marker in styles:
        axis.plot(sigmas, [row[index] for row in chosen], marker=marker, color=color, label=label, linewidth=1.8)
    axis.set_yscale("log")
    axis.set_title(f"r = {radius:g}")
    axis.set_xlabel("noise σ (Gaussian, per coordinate)")
    axis.grid(True, which="both", color="#dddddd", linewidth=0.6)
axes[0][0].set_ylabel("normal error, RMS (degrees)")
axes[0][0].legend(loc="lower right")
figure.suptitle("Normals on 6 analytic surfaces (50,000 points each, mean of the RMS errors)\n"
                "docs/benchmarks.md, \"Accuracy on analytic surfaces\"", fontsize=11)
figure.tight_layout()
figure.savefig(png_path, metadata={"Software": None})
PYTHON

ls -l "$images"/*.png
