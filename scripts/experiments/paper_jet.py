"""§6.2 fragment (Fig. 10, Fig. 11): VCM against CGAL jet fitting.
Usage: paper_jet.py RUNS N BAND OUT.md OUT.csv FIG10.png FIG11.png
(RUNS: fig label method params seconds output groundtruth)."""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from vcm_ply import read_ply

runs = [l.split() for l in open(sys.argv[1]) if l.strip()]
n, nband = int(sys.argv[2]), int(sys.argv[3])
out_md, out_csv, fig10_png, fig11_png = sys.argv[4:8]


def load(path):
    if path.endswith(".csv"):
        t = np.genfromtxt(path, delimiter=",", names=True)
        return {k: t[k] for k in t.dtype.names}
    return read_ply(path)


def angles(a, b):
    c = np.abs(np.sum(a * b, axis=1))
    s = np.linalg.norm(np.cross(a, b), axis=1)
    return np.degrees(np.arctan2(s, c))


def kept_mask(t, fraction=0.9):
    bd = t["boundary_distance"]
    order = np.argsort(-bd, kind="stable")
    keep = np.zeros(len(bd), bool)
    keep[order[: int(round(fraction * len(bd)))]] = True
    return keep


truths, res = {}, []
for fig, label, method, params, secs, out, gt in runs:
    if gt not in truths:
        truths[gt] = read_ply(gt)
    t = truths[gt]
    e = load(out)
    d = np.column_stack([e["d1x"], e["d1y"], e["d1z"]])
    td = np.column_stack([t["true_d1x"], t["true_d1y"], t["true_d1z"]])
    dev = angles(d, td)
    ok = np.isfinite(td[:, 0]) & kept_mask(t)
    k1 = e["k1"]
    res.append(dict(fig=fig, label=label, method=method, params=params, secs=float(secs), dev=dev, ok=ok, e=e, t=t,
                    k1=k1))


def mean(x):
    x = x[np.isfinite(x)]
    return float(np.mean(x)) if len(x) else float("nan")


L = []
a = L.append
a("## Fig. 10 and Fig. 11: against CGAL's jet fitting (§6.2)\n")
a("`bash scripts/experiments/paper_jet.sh`. Jet fitting: `bench/bench_jet_fitting` — at every point, "
  "`CGAL::Monge_via_jet_fitting` (CGAL 5.5, Eigen's SVD) of degree 2 on its K nearest neighbours "
  "(the point included), Monge form of degree 2; d1 = the Monge direction of larger |curvature|. "
  "VCM: `vcm estimate`, d1 of its corrected matrix (docs/method.md). Deviation = the mean unoriented "
  "angle between the estimated and exact d1 on the 90% of points farthest from the border, on the rows "
  "where d1 is defined (κ1 ≠ κ2). Mean d1 deviation in degrees below.\n")
if n != 100000:
    a(f"**Reduced size: {n:,} points (+ {nband:,} in the band) instead of 100,000 (+ 50,000) (EXPERIMENTS_QUICK).**\n")

a("### Fig. 10: an oversampled band\n")
a(f"z = sin(3x) + cos(y) on [0,1]², {n:,} points uniform in (x, y), and the same cloud with {nband:,} more "
  "points uniform in the band |x − y| ≤ 0.025 (`vcm sample sincos --diagonal-band`). \"near the band\": "
  "the regular (non-band) points with |x − y| ≤ 0.05 farther than 0.1 from the border of the domain; "
  "\"band points\": the added points farther than 0.1 from the border; \"interior\": every point farther than 0.1 "
  "from the border.\n")
a("| method | no band: 90% | interior | near the band | with the band: 90% | interior | near the band | band points | seconds (with band) |")
a("|---|---|---|---|---|---|---|---|---|")
csv = ["figure,cloud,method,params,seconds,count,d1_mean_all,d1_mean_near_band,d1_mean_band_rows,k1_rel_mean,d1_mean_interior"]
for w in res:
    t = w["t"]
    inner = t["boundary_distance"] > 0.1
    near = (np.abs(t["x"] - t["y"]) <= 0.05) & (t["band"] == 0) & inner
    w["all"] = mean(w["dev"][w["ok"]])
    w["near"] = mean(w["dev"][w["ok"] & near])
    w["bandrows"] = mean(w["dev"][w["ok"] & (t["band"] == 1) & inner])
    w["inner"] = mean(w["dev"][w["ok"] & inner])
    tk = np.abs(t["true_k1"])
    with np.errstate(divide="ignore", invalid="ignore"):
        krel = np.abs(w["k1"] - tk) / tk
    w["krel"] = mean(krel[w["ok"] & (tk > 0)])
    csv.append(f"{w['fig']},{w['label']},{w['method']},{w['params']},{w['secs']:.1f},{int(w['ok'].sum())},"
               f"{w['all']:.6g},{w['near']:.6g},{w['bandrows']:.6g},{w['krel']:.6g},{w['inner']:.6g}")
f10 = [w for w in res if w["fig"] == "fig10"]
for plain in [w for w in f10 if w["label"] == "sincos"]:
    banded = next(w for w in f10 if w["label"] == "sincos_band" and w["params"] == plain["params"])
    name = "VCM " + plain["params"] if plain["method"] == "vcm" else "jet fitting " + plain["params"]
    a(f"| {name} | {plain['all']:.2f} | {plain['inner']:.2f} | {plain['near']:.2f} | {banded['all']:.2f} | "
      f"{banded['inner']:.2f} | {banded['near']:.2f} | "
      f"{banded['bandrows']:.2f} | {banded['secs']:.0f} |")
summary, pairs = [], []
for plain in [w for w in f10 if w["label"] == "sincos"]:
    banded = next(w for w in f10 if w["label"] == "sincos_band" and w["params"] == plain["params"])
    pairs.append((plain, banded))
    summary.append(f"{'VCM' if plain['method'] == 'vcm' else 'jet ' + plain['params']} {plain['near']:.2f}° → {banded['near']:.2f}°")
a("")
jets = [(p, b) for p, b in pairs if p["method"] == "jet"]
vcm_pair = next(((p, b) for p, b in pairs if p["method"] == "vcm"), None)
unbiased = all(b["near"] <= 1.5 * p["near"] for p, b in jets)
jet_better = vcm_pair is not None and all(b["near"] < vcm_pair[1]["near"] for _, b in jets)
text = "Near the band, without → with it: " + "; ".join(summary) + ". The paper reports jet fitting " \
    "\"strongly biased in the direction of the oversampling\". "
if unbiased:
    text += ("On this noise-free cloud we do not see such a bias for these K (a degree-2 fit of exact samples "
             "is little affected by how they are distributed). ")
else:
    text += "Here too jet fitting degrades near the band for some K. "
if jet_better:
    text += (f"Jet fitting is more accurate than the VCM here; the VCM's ball B(p, 0.055) holds ~{n * np.pi * 0.055 ** 2:.0f} "
             "regular points, across which the curvature varies, and on the 90% set its mean is dominated by the "
             "points within ~r of the border (Fig. 8).")
a("")
a(text)
a("\n![Fig. 10](../figures/paper_fig10_band.png)\n")
a("d1 seen from above on [0.3, 0.7]², without (top) and with (bottom) the band: estimated (red for the "
  "VCM, green for jet fitting) over the exact one (blue); band points in grey.\n")

a("### Fig. 11: a small cylinder between two planes, with noise\n")
a(f"The half-cylinder of radius 0.1 (κ1 = 10) joined tangentially to the planes y = ±0.1 "
  f"(`vcm sample cylinder-planes`, docs/ground_truth.md), {n:,} points, noise uniform in a ball of "
  "radius σ; the planes are 0.2 apart, so at σ = 0.1 points of the two sheets mix. d1 is defined on the "
  "cylinder only (on the planes κ1 = κ2 = 0). The same VCM radii at every σ.\n")
a("| σ | method | mean d1 deviation (°) | mean \\|k1 − 10\\| / 10 | seconds |")
a("|---|---|---|---|---|")
for w in [w for w in res if w["fig"] == "fig11"]:
    sigma = w["label"].split("_")[1]
    name = "VCM " + w["params"] if w["method"] == "vcm" else "jet fitting " + w["params"]
    a(f"| {sigma} | {name} | {w['all']:.2f} | {w['krel']:.3f} | {w['secs']:.0f} |")
f11rows = [w for w in res if w["fig"] == "fig11"]
parts = []
for label in sorted({w["label"] for w in f11rows}, key=lambda s: float(s.split("_")[1])):
    v = next(w for w in f11rows if w["label"] == label and w["method"] == "vcm")
    best = min((w for w in f11rows if w["label"] == label and w["method"] == "jet"), key=lambda w: w["all"])
    parts.append(f"σ = {label.split('_')[1]}: VCM {v['all']:.1f}° vs best jet ({best['params']}) {best['all']:.1f}°")
a("")
a("Summary (mean d1 deviation): " + "; ".join(parts) + ". For reference, a direction drawn at random in the "
  "tangent plane deviates by 45° on average.")
a("\n![Fig. 11](../figures/paper_fig11_cylinder.png)\n")
a("The cylinder seen along its axis (points with |z| < 0.05): d1 estimated by the VCM (red) and by jet "
  "fitting with K = 200 (blue), one row per noise level. Figures per run in `docs/experiments/paper_jet.csv`.\n")
open(out_md, "w").write("\n".join(L) + "\n")
open(out_csv, "w").write("\n".join(csv) + "\n")

rng = np.random.default_rng(0)


def segments(ax, x, y, dx, dy, color, h, lw=0.7):
    nrm = np.hypot(dx, dy)
    nrm[nrm == 0] = 1
    ux, uy = dx / nrm * h, dy / nrm * h
    for i in range(len(x)):
        if np.isfinite(ux[i]):
            ax.plot([x[i] - ux[i], x[i] + ux[i]], [y[i] - uy[i], y[i] + uy[i]], c=color, lw=lw)


cols = [w for w in f10 if w["label"] == "sincos"]
fig, axes = plt.subplots(2, len(cols), figsize=(3.3 * len(cols), 6.6), squeeze=False)
for row, label in enumerate(("sincos", "sincos_band")):
    for col, c in enumerate(cols):
        w = next(w for w in f10 if w["label"] == label and w["params"] == c["params"])
        t, e, ax = w["t"], w["e"], axes[row][col]
        win = (t["x"] > 0.3) & (t["x"] < 0.7) & (t["y"] > 0.3) & (t["y"] < 0.7)
        b = np.flatnonzero(win & (t["band"] == 1))
        if len(b):
            b = b[rng.choice(len(b), size=min(len(b), 3000), replace=False)]
            ax.scatter(t["x"][b], t["y"][b], s=0.3, c="0.75")
        idx = np.flatnonzero(win & (t["band"] == 0))
        idx = idx[np.random.default_rng(1).choice(len(idx), size=min(len(idx), 350), replace=False)]
        segments(ax, t["x"][idx], t["y"][idx], t["true_d1x"][idx], t["true_d1y"][idx], "blue", 0.012, 1.6)
        segments(ax, t["x"][idx], t["y"][idx], e["d1x"][idx], e["d1y"][idx],
                 "red" if w["method"] == "vcm" else "green", 0.012)
        ax.set_xlim(0.3, 0.7); ax.set_ylim(0.3, 0.7); ax.set_aspect("equal"); ax.set_xticks([]); ax.set_yticks([])
        ax.set_title(f"{'VCM' if w['method'] == 'vcm' else 'jet'} {w['params']}{', band' if row else ''}: "
                     f"{w['near']:.1f}° near band", fontsize=8)
plt.tight_layout(); plt.savefig(fig10_png, dpi=110)

f11 = [w for w in res if w["fig"] == "fig11"]
labels = sorted({w["label"] for w in f11}, key=lambda s: float(s.split("_")[1]))
fig, axes = plt.subplots(len(labels), 2, figsize=(8, 2.9 * len(labels)), squeeze=False)
for row, label in enumerate(labels):
    for col, pick in enumerate(("vcm", "jet")):
        cand = [w for w in f11 if w["label"] == label and w["method"] == pick]
        w = cand[0]
        t, e, ax = w["t"], w["e"], axes[row][col]
        sel = np.flatnonzero((np.abs(t["z"]) < 0.05) & (t["x"] < 0.25))
        sel = sel[np.random.default_rng(2).choice(len(sel), size=min(len(sel), 1200), replace=False)]
        ax.scatter(t["x"][sel], t["y"][sel], s=0.5, c="0.6")
        segments(ax, t["x"][sel], t["y"][sel], e["d1x"][sel], e["d1y"][sel], "red" if pick == "vcm" else "blue", 0.012)
        ax.set_aspect("equal"); ax.set_xlim(-0.25, 0.25); ax.set_ylim(-0.25, 0.25)
        ax.set_title(f"σ = {label.split('_')[1]}: {'VCM' if pick == 'vcm' else 'jet'} {w['params']}, "
                     f"{w['all']:.1f}°", fontsize=8)
plt.tight_layout(); plt.savefig(fig11_png, dpi=110)
