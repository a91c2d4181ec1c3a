"""Fig. 9 and Figs. 1/14 fragment: renderings of real models coloured by the estimate.
Usage: paper_real.py RUNS EST N OUT.md FIG9.png FIG14.png VCM
(RUNS: kind model; EST: model seconds R=..,r=.. estimate json feature-bytes counts)."""
import json
import sys

import numpy as np

from vcm_render import render_tiles

runs = [l.split() for l in open(sys.argv[1]) if l.strip()]
est = {l.split()[0]: l.split() for l in open(sys.argv[2]) if l.strip()}
n = int(sys.argv[3])
out_md, fig9_png, fig14_png, vcm = sys.argv[4:8]
# View of each model: which axis is up, and the azimuth (degrees) about it.
# (up axis, azimuth[, elevation]); blade is a 10 x 129 x 0.65 plate: seen from above its face.
VIEWS = {"bunny00": ("y", 30), "elephant": ("y", 60), "fandisk": ("y", 35), "blade": ("z", 0, 60)}


def view_options(model):
    """`vcm render` camera options for VIEWS[model]: the direction towards the viewer and the up axis."""
    if model == "blade":  # a plate in the x-y plane seen from above, its long side (y) across the frame
        return ["--view", "0.25,0,1", "--up", "1,0,0"]
    up, azim, *elevation = VIEWS.get(model, ("z", 30))
    a, e = np.radians(azim), np.radians(elevation[0] if elevation else 20)
    along = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])  # in (right, depth, up) order
    # The permuted axes of each up choice, back in the model's x y z.
    view = {"z": along, "y": along[[1, 2, 0]], "x": along[[2, 0, 1]]}[up]
    up_vector = {"z": (0, 0, 1), "y": (0, 1, 0), "x": (1, 0, 0)}[up]
    return ["--view", ",".join(f"{c:.4f}" for c in view), "--up", ",".join(str(c) for c in up_vector)]


L = []
a = L.append
a("## Fig. 9 and Figs. 1 / 14: real models\n")
a("`bash scripts/experiments/paper_real.sh`. The paper's Horse, Max Planck, Caesar, Bimba and Nicolò "
  "clouds are not available here; we use the meshes of `examples/data/meshes` (CGAL's data, CC0: "
  f"see examples/data/README.md), each sampled uniformly by area with {n:,} points (`vcm sample MESH --seed 1`), "
  "and `vcm estimate` with its defaults (r such that B(p, r) holds ~50 points, R = min(r, radius of ~50 samples) = r, --min-angle 30). "
  "Renderings: `vcm render` (docs/render.md), orthographic.\n")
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
    render_tiles(vcm, [(est[model][3], f"{model}: mean absolute curvature",
                        ["--color", "mean_abs_curvature", *view_options(model)]) for model in curv], fig9_png)
    a("![Fig. 9](../figures/paper_fig9_curvature.png)\n")
    a("Fig. 9-like, drawn by `vcm render --color mean_abs_curvature`: κ1 + κ2 on viridis, clipped to its "
      "2nd–98th percentiles.\n")
if feat:
    render_tiles(vcm, [(est[model][3], f"{model}: edges (red), corners (blue)",
                        ["--color", "features", *view_options(model)]) for model in feat], fig14_png)
    a("![Figs. 1/14](../figures/paper_fig14_features.png)\n")
    a("Figs. 1/14-like: points with `edge` = 1 in red, `corner` = 1 in blue (corners are also edges), the "
      "others in grey.\n")
open(out_md, "w").write("\n".join(L) + "\n")
