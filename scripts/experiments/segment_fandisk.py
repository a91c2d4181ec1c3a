#!/usr/bin/env python3
"""Fandisk segmentation (paper §8, Fig. 16): scores `vcm segment` labels against the mesh's smooth
patches and draws the figure (the clouds drawn by `vcm render`, $VCM or build/vcm).

Usage: segment_fandisk.py SEGMENTED TRUTH DIAGRAM RADIUS FIGURE [SUMMARY]
  SEGMENTED  `vcm segment` output (.ply or .csv with x y z edge corner geodesic_distance label)
  TRUTH      `segment_tool patches` output: "patch border_distance" per point, same order
  DIAGRAM    the --diagram CSV
  RADIUS     r: the ARI is computed on the points farther than r from every patch border
  FIGURE     PNG to write (ground truth, features, g, labels, persistence diagram)
  SUMMARY    optional file receiving the figures as "key value" lines
"""
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from labelings import adjusted_rand_index


def read_cloud(path):
    """Columns of a vcm .csv or binary little-endian .ply (double and int properties)."""
    if path.endswith(".csv"):
        data = np.genfromtxt(path, delimiter=",", names=True)
        return {name: data[name] for name in data.dtype.names}
    with open(path, "rb") as f:
        header, properties, count = [], [], 0
        while True:
            line = f.readline().decode("ascii").strip()
            header.append(line)
            if line.startswith("element vertex"):
                count = int(line.split()[2])
            elif line.startswith("property"):
                _, kind, name = line.split()
                properties.append((name, "<f8" if kind == "double" else "<i4"))
            elif line == "end_header":
                break
        if "format binary_little_endian 1.0" not in header:
            sys.exit(f"{path}: only binary little-endian PLY is read here (vcm's default)")
        data = np.fromfile(f, dtype=np.dtype(properties), count=count)
    return {name: data[name] for name, _ in properties}


def main():
    if len(sys.argv) < 6:
        sys.exit(__doc__)
    cloud = read_cloud(sys.argv[1])
    truth = np.loadtxt(sys.argv[2])
    diagram = np.genfromtxt(sys.argv[3], delimiter=",", names=True)
    radius, figure = float(sys.argv[4]), sys.argv[5]
    patch, border = truth[:, 0].astype(int), truth[:, 1]
    labels = cloud["label"].astype(int)
    interior = border > radius
    ari_interior = adjusted_rand_index(patch[interior], labels[interior])
    ari_all = adjusted_rand_index(patch, labels)
    summary = {
        "points": len(labels), "patches": patch.max() + 1, "segments": labels.max() + 1,
        "interior_points": int(interior.sum()), "ari_interior": round(ari_interior, 4), "ari_all": round(ari_all, 4),
        "feature_points": int(((cloud["edge"] != 0) | (cloud["corner"] != 0)).sum()),
    }
    for key, value in summary.items():
        print(f"{key} {value}")
    if len(sys.argv) > 6:
        with open(sys.argv[6], "w") as f:
            f.writelines(f"{key} {value}\n" for key, value in summary.items())

    # The figure, as in Fig. 16: four views of the cloud drawn by `vcm render` (docs/render.md), one
    # side seen, and the persistence diagram. The mesh patches go to a cloud of their own, as its
    # `label` column, so that the renderer's categorical colours draw them too.
    vcm = os.environ.get("VCM", "build/vcm")
    view = ["--view", "1,-0.8,0.6", "--up", "0,1,0", "--zoom", "1.3", "--width", "560", "--height", "480"]
    panels = [
        ("(a) mesh patches (dihedral < 30°)", "patches", ["--color", "label", "--no-legend"]),
        ("(b) feature points (edge or corner)", sys.argv[1], ["--color", "features", "--no-legend"]),
        ("(c) g: geodesic distance to the features", sys.argv[1],
         ["--color", "geodesic_distance", "--range", f"0,{np.percentile(cloud['geodesic_distance'][np.isfinite(cloud['geodesic_distance'])], 99.5):.6g}"]),
        (f"(d) vcm segment: K = {labels.max() + 1}, ARI = {ari_interior:.3f}", sys.argv[1], ["--color", "label", "--no-legend"]),
    ]
    fig = plt.figure(figsize=(20, 5.2))
    with tempfile.TemporaryDirectory() as folder:
        patches_ply = os.path.join(folder, "patches.ply")
        with open(patches_ply, "w") as f:
            f.write(f"ply\nformat ascii 1.0\nelement vertex {len(labels)}\n")
            f.write("".join(f"property double {name}\n" for name in ("x", "y", "z", "nx", "ny", "nz")))
            f.write("property int label\nend_header\n")
            columns = np.column_stack([cloud[name] for name in ("x", "y", "z", "nx", "ny", "nz")])
            f.writelines(f"{' '.join(repr(float(v)) for v in row)} {int(p)}\n" for row, p in zip(columns, patch))
        for k, (title, source, options) in enumerate(panels):
            png = os.path.join(folder, f"panel{k}.png")
            subprocess.run([vcm, "render", patches_ply if source == "patches" else source, "-o", png, *view, *options],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            axis = fig.add_subplot(1, 5, k + 1)
            axis.imshow(plt.imread(png))
            axis.set_title(title, fontsize=10)
            axis.set_axis_off()
    axis = fig.add_subplot(1, 5, 5)
    finite = np.isfinite(diagram["death"])
    axis.scatter(diagram["birth"][finite], diagram["death"][finite], s=8, c="tab:red", label="peaks (birth, death)")
    top = np.nanmax(diagram["birth"][np.isfinite(diagram["birth"])])
    axis.scatter(diagram["birth"][~finite], np.zeros((~finite).sum()) - 0.05 * top, s=14, marker="^", c="tab:green",
                 label="never dies")
    axis.plot([0, top], [0, top], "k-", lw=0.6)
    axis.set_xlabel("birth (min(g, σ) at the peak)")
    axis.set_ylabel("death (min(g, σ) at the merge)")
    axis.set_title("(e) persistence diagram of min(g, σ)", fontsize=10)
    axis.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(figure, dpi=110)


if __name__ == "__main__":
    main()
