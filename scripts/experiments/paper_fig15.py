"""Fig. 15 fragment. Usage: paper_fig15.py RUNS N R r MIN_ANGLE OUT.md OUT.csv OUT.png
(RUNS: angle seconds json estimate groundtruth)."""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from vcm_ply import read_ply

runs = [l.split() for l in open(sys.argv[1]) if l.strip()]
n, R, r, min_angle = int(sys.argv[2]), sys.argv[3], float(sys.argv[4]), sys.argv[5]
out_md, out_csv, out_png = sys.argv[6:9]


def g(d, *keys):
    for k in keys:
        d = d.get(k) if isinstance(d, dict) else None
    return d


def fmt(x, digits=3):
    return "—" if x is None else f"{x:.{digits}g}"


rows = []
for angle, secs, path, est, gt in runs:
    j = json.load(open(path))
    e = read_ply(est)
    t = read_ply(gt)
    edge = e["edge"] > 0
    inner = t["boundary_distance"] > r  # away from the open border
    rows.append(dict(angle=float(angle), secs=float(secs), j=j, detected=int(edge.sum()),
                     detected_inner=int((edge & inner).sum()), boundary=int((e["boundary"] > 0).sum()),
                     e=e, t=t))

with open(out_csv, "w") as f:
    f.write("angle,points,seconds,detected,detected_off_border,boundary,precision,recall,f1,"
            "delta_inf,delta_1,alpha_1,delta_inf_prime,delta_1_prime\n")
    for w in rows:
        j = w["j"]
        vals = [g(j, "edges", "precision"), g(j, "edges", "recall"), g(j, "edges", "f1"),
                g(j, "detected_to_real", "half_hausdorff"), g(j, "detected_to_real", "mean_distance"),
                g(j, "detected_to_real", "mean_angle_degrees"), g(j, "real_to_detected", "half_hausdorff"),
                g(j, "real_to_detected", "mean_distance")]
        f.write(",".join([f"{w['angle']:g}", str(n), f"{w['secs']:.1f}", str(w["detected"]), str(w["detected_inner"]),
                          str(w["boundary"])] + ["" if v is None else f"{v:.6g}" for v in vals]) + "\n")

L = []
a = L.append
a("## Fig. 15: sharp edges of low external angle (§7.3.2)\n")
a(f"`bash scripts/experiments/paper_fig15.sh`: the folded rectangle (two 1 × 2 faces meeting along the "
  f"y axis, external angle α between their normals; docs/ground_truth.md), {n:,} points, "
  f"`vcm estimate -R {R} -r {r:g} --min-angle {min_angle}` for every α (the same radius and threshold "
  "throughout, as the paper's). α = 0 is a flat square: a control for false detections. Precision and "
  f"recall are point-wise, a point being a real edge point within {r:g} (= r) of the fold; δ and α1 are "
  "the §7.3.1 oriented-set figures against the dense sampling of the fold. Points within r of the open "
  "border are flagged `boundary`, not `edge` (docs/method.md).\n")
if n != 100000:
    a(f"**Reduced size: {n:,} points instead of 100,000 (EXPERIMENTS_QUICK).**\n")
a("| α (°) | detected | precision | recall | F1 | δ∞ | δ1 | α1 (°) | δ′∞ | δ′1 | boundary points | seconds |")
a("|---|---|---|---|---|---|---|---|---|---|---|---|")
for w in rows:
    j = w["j"]
    a(f"| {w['angle']:g} | {w['detected']} | {fmt(g(j, 'edges', 'precision'))} | {fmt(g(j, 'edges', 'recall'))} | "
      f"{fmt(g(j, 'edges', 'f1'))} | {fmt(g(j, 'detected_to_real', 'half_hausdorff'))} | "
      f"{fmt(g(j, 'detected_to_real', 'mean_distance'))} | {fmt(g(j, 'detected_to_real', 'mean_angle_degrees'))} | "
      f"{fmt(g(j, 'real_to_detected', 'half_hausdorff'))} | {fmt(g(j, 'real_to_detected', 'mean_distance'))} | "
      f"{w['boundary']} | {w['secs']:.0f} |")
a("")
a("![folded rectangle](../figures/paper_fig15_folded.png)\n")
a("Each panel: the cloud seen along the z axis (grey, a random subset), detected edge points in red "
  "drawn as short segments along their estimated direction e3, points flagged boundary in blue.\n")
open(out_md, "w").write("\n".join(L) + "\n")

rng = np.random.default_rng(0)
fig, axes = plt.subplots(1, len(rows), figsize=(2.6 * len(rows), 4.2))
for ax, w in zip(np.atleast_1d(axes), rows):
    e = w["e"]
    x, y = e["x"], e["y"]
    sub = rng.choice(len(x), size=min(len(x), 5000), replace=False)
    ax.scatter(x[sub], y[sub], s=0.2, c="0.7")
    b = np.flatnonzero(e["boundary"] > 0)
    b = b[rng.choice(len(b), size=min(len(b), 3000), replace=False)] if len(b) else b
    ax.scatter(x[b], y[b], s=0.2, c="tab:blue")
    ie = np.flatnonzero(e["edge"] > 0)
    ie = ie[rng.choice(len(ie), size=min(len(ie), 1500), replace=False)] if len(ie) else ie
    h = 0.03
    for i in ie:
        ax.plot([x[i] - h * e["ex"][i], x[i] + h * e["ex"][i]], [y[i] - h * e["ey"][i], y[i] + h * e["ey"][i]],
                c="red", lw=0.5)
    ax.set_title(f"α = {w['angle']:g}°: {w['detected']} edge pts", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xticks([]); ax.set_yticks([])
plt.tight_layout()
plt.savefig(out_png, dpi=110)
