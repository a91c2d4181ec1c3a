"""Fig. 8 fragment. Usage: paper_fig8.py RUNS N OUT.md OUT.csv DEVIATION.png DIRECTIONS.png
(RUNS: shape R r seconds json estimate-or-- groundtruth)."""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from vcm_ply import read_ply

runs = [l.split() for l in open(sys.argv[1]) if l.strip()]
n = int(sys.argv[2])
out_md, out_csv, out_png, out_dir_png = sys.argv[3:7]
res = []
for shape, R, r, secs, path, est, gt in runs:
    j = json.load(open(path))
    res.append(dict(shape=shape, R=float(R), r=float(r), secs=float(secs), d1=j["first_direction_degrees"],
                    d2=j["second_direction_degrees"], k=j["mean_abs_curvature_relative"], est=est, gt=gt,
                    normal=j["normal_angle_degrees"],
                    d1_70=json.load(open(path[:-5] + "_70.json"))["first_direction_degrees"]))

with open(out_csv, "w") as f:
    f.write("shape,points,R,r,seconds,d1_count,d1_mean,d1_rms,d2_mean,normal_mean,mean_abs_curvature_rel_mean,d1_mean_keep70\n")
    for w in res:
        f.write(f"{w['shape']},{n},{w['R']:g},{w['r']:g},{w['secs']:.1f},{w['d1']['count']},{w['d1']['mean']:.6g},"
                f"{w['d1']['rms']:.6g},{w['d2']['mean']:.6g},{w['normal']['mean']:.6g},{w['k']['mean']:.6g},"
                f"{w['d1_70']['mean']:.6g}\n")

titles = {"sincos": "z = sin(3x) + cos(y)", "exp": "z = exp(−x²) + exp(−y²)"}
L = []
a = L.append
a("## Fig. 8: principal directions on two parametric surfaces (§6.1)\n")
a(f"`bash scripts/experiments/paper_fig8.sh`: {n:,} points uniform in the (x, y) domain "
  "(`vcm sample sincos|exp --seed 1`), `vcm estimate -R R -r r`, `vcm evaluate --keep-fraction 0.9`: "
  "the mean unoriented angle between the estimated and exact principal directions d1 (larger |κ|) and "
  "d2 on the 90% of points farthest from the border of the domain, over the rows where the truth is "
  "defined (not at umbilics). In brackets, d1 on the 70% farthest from the border: the points within "
  "about r of the border, whose directions follow the border (Fig. 7), weigh on the 90% figure. The paper plots this deviation for its R and r without stating the "
  "grid; Fig. 7 uses R = 1, r = 0.055.\n")
if n != 100000:
    a(f"**Reduced size: {n:,} points instead of 100,000 and a 2 × 2 grid (EXPERIMENTS_QUICK).**\n")
for shape in ("sincos", "exp"):
    sub = [w for w in res if w["shape"] == shape]
    Rs = sorted({w["R"] for w in sub}); rs = sorted({w["r"] for w in sub})
    a(f"**{titles[shape]}**: mean deviation of d1 / d2 (degrees) on the 90% farthest from the border "
      "[d1 on the 70% farthest]\n")
    a("| R \\ r | " + " | ".join(f"{r:g}" for r in rs) + " |")
    a("|---|" + "---|" * len(rs))
    for R in Rs:
        cells = []
        for r in rs:
            w = next(w for w in sub if w["R"] == R and w["r"] == r)
            cells.append(f"{w['d1']['mean']:.2f} / {w['d2']['mean']:.2f} [{w['d1_70']['mean']:.2f}]")
        a(f"| {R:g} | " + " | ".join(cells) + " |")
    a("")
a("![deviation](../figures/paper_fig8_deviation.png)\n")
a("![directions](../figures/paper_fig7_directions.png)\n")
a("Fig. 7-like: estimated d1 (red) and exact d1 (blue) at R = 1, r = 0.055 on a random subset of the "
  "points, seen from above. With R > r, as here, `vcm estimate` uses eq. 6.10, which follows the border of the "
  "domain near it (§6.1); `--curvature fit` (the quadric fit in the VCM's frame) follows the surface there too. "
  "Normals, curvature and the other figures per run are in `docs/experiments/paper_fig8.csv`.\n")
open(out_md, "w").write("\n".join(L) + "\n")

fig, axes = plt.subplots(1, 2, figsize=(10, 4))
for ax, shape in zip(axes, ("sincos", "exp")):
    sub = [w for w in res if w["shape"] == shape]
    for R in sorted({w["R"] for w in sub}):
        pts = sorted((w["r"], w["d1"]["mean"], w["d2"]["mean"]) for w in sub if w["R"] == R)
        line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"d1, R = {R:g}")
        ax.plot([p[0] for p in pts], [p[2] for p in pts], "s--", c=line.get_color(), alpha=0.6, label=f"d2, R = {R:g}")
    ax.set_xlabel("convolution radius r"); ax.set_ylabel("mean deviation (degrees)")
    ax.set_title(titles[shape]); ax.set_ylim(bottom=0); ax.grid(alpha=0.3); ax.legend(fontsize=7)
plt.tight_layout(); plt.savefig(out_png, dpi=110)

fig, axes = plt.subplots(1, 2, figsize=(10, 5))
rng = np.random.default_rng(0)
for ax, shape in zip(axes, ("sincos", "exp")):
    w = next((w for w in res if w["shape"] == shape and w["est"] != "-"), None)
    if w is None:
        ax.set_axis_off(); continue
    e, t = read_ply(w["est"]), read_ply(w["gt"])
    idx = rng.choice(len(e["x"]), size=min(len(e["x"]), 700), replace=False)
    h = 0.02
    for i in idx:
        for (dx, dy, c) in ((e["d1x"][i], e["d1y"][i], "red"), (t["true_d1x"][i], t["true_d1y"][i], "blue")):
            if np.isfinite(dx):
                nrm = np.hypot(dx, dy) or 1.0
                ax.plot([e["x"][i] - h * dx / nrm, e["x"][i] + h * dx / nrm],
                        [e["y"][i] - h * dy / nrm, e["y"][i] + h * dy / nrm], c=c, lw=0.6)
    ax.set_aspect("equal"); ax.set_title(f"{titles[shape]}: d1 (red est., blue exact)", fontsize=9)
plt.tight_layout(); plt.savefig(out_dir_png, dpi=110)
