"""Fig. 9 and Figs. 1/14 fragment: renderings of real models coloured by the estimate.
Usage: paper_real.py RUNS EST N OUT.md FIG9.png FIG14.png
(RUNS: kind model; EST: model seconds R=..,r=.. estimate json feature-bytes counts)."""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from vcm_ply import read_ply

runs = [l.split() for l in open(sys.argv[1]) if l.strip()]
est = {l.split()[0]: l.split() for l in open(sys.argv[2]) if l.strip()}
n = int(sys.argv[3])
out_md, fig9_png, fig14_png = sys.argv[4:7]
# View of each model: which axis is up, and the azimuth (degrees) about it.
# (up axis, azimuth[, elevation]); blade is a 10 x 129 x 0.65 plate: seen from above its face.
VIEWS = {"bunny00": ("y", 30), "elephant": ("y", 60), "fandisk": ("y", 35), "blade": ("z", 0, 60)}


def project(P, N, up, azim, elev=20):
    """Orthographic view: returns screen (u, v), depth and whether the (outward) normal faces the viewer."""
    perm = {"z": [0, 1, 2], "y": [2, 0, 1], "x": [1, 2, 0]}[up]
    P, N = P[:, perm], N[:, perm]
    a, e = np.radians(azim), np.radians(elev)
    view = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])  # towards the viewer
    right = np.array([-np.sin(a), np.cos(a), 0.0])
    upv = np.cross(view, right)
    return P @ right, P @ upv, P @ view, N @ view


def render(ax, e, values, model, cmap=None, vmin=None, vmax=None, colors=None, size=0.6):
    P = np.column_stack([e["x"], e["y"], e["z"]])
    P = P - P.mean(axis=0)
    N = np.column_stack([e["nx"], e["ny"], e["nz"]])
    up, azim, *elevation = VIEWS.get(model, ("z", 30))
    u, v, depth, facing = project(P, N, up, azim, *elevation)
    # Painter's order; back-facing points (normals are oriented away from the centroid) are dropped.
    keep = np.flatnonzero(facing > -0.1)
    keep = keep[np.argsort(depth[keep])]
    if colors is not None:
        ax.scatter(u[keep], v[keep], s=size, c=colors[keep], linewidths=0)
        sc = None
    else:
        sc = ax.scatter(u[keep], v[keep], s=size, c=values[keep], cmap=cmap, vmin=vmin, vmax=vmax, linewidths=0)
    ax.set_aspect("equal"); ax.set_axis_off()
    return sc


L = []
a = L.append
a("## Fig. 9 and Figs. 1 / 14: real models\n")
a("`bash scripts/experiments/paper_real.sh`. The paper's Horse, Max Planck, Caesar, Bimba and Nicolò "
  "clouds are not available here; we use the meshes of `examples/data/meshes` (CGAL's data, CC0: "
  f"see its LICENSES.md), each sampled uniformly by area with {n:,} points (`vcm sample MESH --seed 1`), "
  "and `vcm estimate` with its defaults (r such that B(p, r) holds ~50 points, R = min(r, radius of ~50 samples) = r, --min-angle 30). "
  "Renderings: orthographic views of the points whose (outward) normal faces the viewer, drawn back to "
  "front.\n")
if n != 200000:
    a(f"**Reduced size: {n:,} points instead of 200,000 (EXPERIMENTS_QUICK).**\n")
a("| model | points | R, r (derived) | seconds | vcm estimate's counts | edges vs the mesh's sharp edges (> 30°), distance r |")
a("|---|---|---|---|---|---|")
for model, row in est.items():
    j = json.load(open(row[4]))
    ed = j.get("edges") or {}
    score = "—"
    if ed.get("real"):
        score = (f"precision {ed['precision']:.3f}, recall {ed['recall']:.3f}, F1 {ed['f1']:.3f} "
                 f"({ed['real']} real edge points)")
    a(f"| {model} | {n:,} | {row[2]} | {float(row[1]):.0f} | {row[6].replace('_', ' ')} | {score} |")
a("")
a("The last column is meaningful for the CAD models (fandisk, blade) only: on the smooth scans the mesh's edges "
  "of dihedral angle > 30° are artefacts of the tessellation, not features of the surface.\n")
curv = [m for k, m in runs if k == "curvature"]
feat = [m for k, m in runs if k == "features"]
if curv:
    fig, axes = plt.subplots(1, len(curv), figsize=(5.5 * len(curv), 5), squeeze=False)
    for ax, model in zip(axes[0], curv):
        e = read_ply(est[model][3])
        k = e["mean_abs_curvature"]
        lo, hi = np.nanpercentile(k, 2), np.nanpercentile(k, 98)
        sc = render(ax, e, k, model, cmap="spring_r", vmin=lo, vmax=hi)
        plt.colorbar(sc, ax=ax, shrink=0.6, label="κ1 + κ2")
        ax.set_title(f"{model}: mean absolute curvature", fontsize=10)
    plt.tight_layout(); plt.savefig(fig9_png, dpi=110)
    a("![Fig. 9](../figures/paper_fig9_curvature.png)\n")
    a("Fig. 9-like: `mean_abs_curvature` = κ1 + κ2 on the colour map `spring_r` (yellow low, magenta "
      "high), clipped to its 2nd–98th percentiles.\n")
if feat:
    fig, axes = plt.subplots(1, len(feat), figsize=(5.5 * len(feat), 5), squeeze=False)
    for ax, model in zip(axes[0], feat):
        e = read_ply(est[model][3])
        colors = np.full((len(e["x"]), 3), 0.8)
        colors[e["edge"] > 0] = (0.85, 0.05, 0.05)
        colors[e["corner"] > 0] = (0.1, 0.2, 0.9)
        render(ax, e, None, model, colors=colors)
        ax.set_title(f"{model}: edges (red), corners (blue)", fontsize=10)
    plt.tight_layout(); plt.savefig(fig14_png, dpi=110)
    a("![Figs. 1/14](../figures/paper_fig14_features.png)\n")
    a("Figs. 1/14-like: points with `edge` = 1 in red, `corner` = 1 in blue (corners are also edges), the "
      "others in grey.\n")
open(out_md, "w").write("\n".join(L) + "\n")
