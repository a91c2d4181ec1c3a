#!/usr/bin/python3
"""The differential-estimator benchmark (docs/benchmarks.md, "Accuracy on analytic surfaces").

The protocol of "Survey on differential estimators for 3D point clouds" (CGF 45(2), 2026) on
vcm's own implicit surfaces: each shape normalised so that the largest distance to the barycentre
is 1, N points uniform by area, i.i.d. Gaussian noise sigma per coordinate, ball neighbourhoods
of radius r; errors over ALL points (nothing discarded): RMS of the unoriented normal angle in
degrees, RMSE of the unsigned principal curvatures sorted by magnitude (kmin = min |k|,
kmax = max |k|, on estimate and truth alike). It also counts the points that vcm flags as sharp
edges (`edge` = 1) and as open border (`boundary` = 1): the shapes are smooth, every edge is false.

Methods, run on the same clouds in the same run:
  vcm      `vcm estimate CLOUD -r r` (every other option at its default, as a user runs it)
  PCA      Open3D's estimate_normals with KDTreeSearchParamRadius(r) (Debian python3-open3d)
  jet      CGAL's Monge jet fitting (bench_jet_fitting, degree 2 = the osculating 2-jet in Monge
           form), on the K nearest neighbours with K the mean number of points in B(p, r)
The survey's published means (its Table, r = 0.1, estimators that use only the points) are printed
beside them: they are quoted, not re-measured.

Usage: bench/bench_differential.py [--build build] [--n 50000] [--sigmas 0,0.0025,0.005,0.01]
                                   [--radii 0.05,0.1] [--shapes a,b,...] [--methods vcm,pca,jet]
                                   [--work DIR] [--json FILE] [--vcm-args "..."]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "experiments"))
from vcm_ply import read_ply  # noqa: E402

CLOSED = ["ellipsoid", "cassini", "implicit-torus"]
# Not in the default set: normalised, its radius of curvature falls below r = 0.1 on 12% of its
# points (kr up to 1.7), where every ball estimator sees a crease; run it with --shapes tanglecube.
STRESS = ["tanglecube"]
OPEN = ["open-cylinder", "saddle", "paraboloid"]

# The survey's means over its shapes at r = 0.1 (normals RMS in degrees, curvature RMSE), for the
# best points-only estimator at each noise level and the runners-up it names.
PUBLISHED = {
    0.0: ("jet 0.04 (2-Monge 0.32, PCA 0.46)", "jet 0.0082", "jet 0.036"),
    0.0025: ("Ponca sphere 0.73 (2-Monge 0.76)", "2-Monge 0.23 (jet 0.52)", "2-Monge 0.29 (jet 0.89)"),
    0.005: ("Ponca sphere 1.07 (PCA 1.32, jet 2.15)", "2-Monge 0.41 (jet 0.89)", "2-Monge 0.49 (jet 1.78)"),
    0.01: ("Ponca sphere 1.88 (PCA 2.54, jet 4.08)", "2-Monge 0.70 (PCA 1.08)", "2-Monge 0.91 (PCA 2.02)"),
}
# The best published figures, the targets of docs/benchmarks.md (normals, kmin, kmax).
BEST = {0.0: (0.46, 0.0164, 0.072), 0.0025: (0.73, 0.23, 0.29), 0.005: (1.07, 0.41, 0.49), 0.01: (1.88, 0.70, 0.91)}


def run(command, log):
    started = time.perf_counter()
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seconds = time.perf_counter() - started
    with open(log, "a") as f:
        f.write("$ " + " ".join(command) + "\n" + result.stdout + "\n")
    if result.returncode != 0:
        sys.exit(f"bench_differential: {' '.join(command)} failed ({result.returncode}); see {log}")
    return seconds, result.stdout


def normal_rms(estimated, truth):
    estimated = estimated / np.linalg.norm(estimated, axis=1, keepdims=True)
    cosine = np.clip(np.abs(np.sum(estimated * truth, axis=1)), 0.0, 1.0)
    angle = np.degrees(np.arccos(cosine))
    angle[~np.isfinite(angle)] = 90.0  # a missing normal counts as the worst
    return float(np.sqrt(np.mean(angle**2)))


def curvature_rmse(k_a, k_b, truth_a, truth_b):
    est = np.sort(np.abs(np.column_stack([k_a, k_b])), axis=1)
    true = np.sort(np.abs(np.column_stack([truth_a, truth_b])), axis=1)
    error = est - true
    error[~np.isfinite(error)] = np.nan
    return float(np.sqrt(np.nanmean(error[:, 0] ** 2))), float(np.sqrt(np.nanmean(error[:, 1] ** 2)))


def mean_ball_count(points, radius):
    import open3d as o3d
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    tree = o3d.geometry.KDTreeFlann(cloud)
    rows = np.linspace(0, len(points) - 1, min(2000, len(points))).astype(int)
    return float(np.mean([tree.search_radius_vector_3d(points[i], radius)[0] for i in rows]))


def pca_normals(points, radius):
    import open3d as o3d
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    started = time.perf_counter()
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamRadius(radius))
    return time.perf_counter() - started, np.asarray(cloud.normals)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--n", type=int, default=50000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--sigmas", default="0,0.0025,0.005,0.01")
    parser.add_argument("--radii", default="0.05,0.1")
    parser.add_argument("--shapes", default=",".join(CLOSED + OPEN))
    parser.add_argument("--methods", default="vcm,pca,jet")
    parser.add_argument("--vcm-args", default="", help="extra options for vcm estimate (default: none)")
    parser.add_argument("--work", default=None, help="folder for the clouds (default: a temporary one)")
    parser.add_argument("--json", default=None, help="write every figure to this file")
    args = parser.parse_args()

    vcm = os.path.join(args.build, "vcm")
    jet = os.path.join(args.build, "bench", "bench_jet_fitting")
    methods = args.methods.split(",")
    for needed, path in (("vcm", vcm), ("jet", jet)):
        if needed in methods and not os.access(path, os.X_OK):
            sys.exit(f"bench_differential: {path} missing (bash scripts/build.sh)")
    if "pca" in methods:
        try:
            import open3d  # noqa: F401
        except ImportError:
            sys.exit("bench_differential: Open3D missing (apt-get install python3-open3d)")
    work = args.work or tempfile.mkdtemp(prefix="vcm_differential_")
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "log.txt")
    sigmas = [float(s) for s in args.sigmas.split(",")]
    radii = [float(r) for r in args.radii.split(",")]
    shapes = args.shapes.split(",")
    print(f"[bench] {len(shapes)} shapes x {len(sigmas)} noise levels x {len(radii)} radii, N = {args.n}, "
          f"methods {','.join(methods)}; clouds and log in {work}", flush=True)

    rows = []  # one dict per (shape, sigma, r, method)
    for shape in shapes:
        for sigma in sigmas:
            truth_path = os.path.join(work, f"{shape}_{sigma:g}.ply")
            run([vcm, "sample", shape, "-n", str(args.n), "--noise", f"{sigma:g}", "--noise-model", "gaussian",
                 "--seed", str(args.seed), "-o", truth_path], log)
            truth = read_ply(truth_path)
            points = np.column_stack([truth["x"], truth["y"], truth["z"]])
            true_normals = np.column_stack([truth["true_nx"], truth["true_ny"], truth["true_nz"]])
            for radius in radii:
                base = dict(shape=shape, sigma=sigma, r=radius)
                if "vcm" in methods:
                    out = os.path.join(work, f"{shape}_{sigma:g}_{radius:g}_vcm.ply")
                    seconds, messages = run([vcm, "estimate", truth_path, "-o", out, "-r", f"{radius:g}"]
                                            + args.vcm_args.split(), log)
                    e = read_ply(out)
                    kmin, kmax = curvature_rmse(e["k1"], e["k2"], truth["true_k1"], truth["true_k2"])
                    rows.append(dict(base, method="vcm", normal_rms=normal_rms(
                        np.column_stack([e["nx"], e["ny"], e["nz"]]), true_normals), kmin_rmse=kmin, kmax_rmse=kmax,
                        edge_percent=100.0 * float(np.mean(e["edge"])),
                        corner_percent=100.0 * float(np.mean(e["corner"])),
                        boundary_percent=100.0 * float(np.mean(e["boundary"])), seconds=seconds,
                        warnings=[m for m in messages.splitlines() if "warning" in m]))
                if "pca" in methods:
                    seconds, normals = pca_normals(points, radius)
                    rows.append(dict(base, method="pca", normal_rms=normal_rms(normals, true_normals), seconds=seconds))
                if "jet" in methods:
                    k = max(10, int(round(mean_ball_count(points, radius))))
                    out = os.path.join(work, f"{shape}_{sigma:g}_{radius:g}_jet.csv")
                    seconds, _ = run([jet, truth_path, "--k", str(k), "--degree", "2", "-o", out], log)
                    j = np.genfromtxt(out, delimiter=",", names=True)
                    kmin, kmax = curvature_rmse(j["k1"], j["k2"], truth["true_k1"], truth["true_k2"])
                    rows.append(dict(base, method="jet", k=k, normal_rms=normal_rms(
                        np.column_stack([j["nx"], j["ny"], j["nz"]]), true_normals), kmin_rmse=kmin, kmax_rmse=kmax,
                        seconds=seconds))
                for row in rows[-len(methods):]:
                    figures = "  ".join(f"{key}={row[key]:.4g}" for key in
                                        ("normal_rms", "kmin_rmse", "kmax_rmse", "edge_percent", "boundary_percent",
                                         "seconds") if key in row)
                    print(f"[bench] {shape:15s} sigma={sigma:<7g} r={radius:<5g} {row['method']:4s} {figures}",
                          flush=True)

    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    print_tables(rows, shapes, sigmas, radii, methods)


def mean_of(rows, key, **where):
    values = [row[key] for row in rows if key in row and all(row[k] == v for k, v in where.items())]
    return float(np.mean(values)) if values else float("nan")


def print_tables(rows, shapes, sigmas, radii, methods):
    for radius in radii:
        print(f"\n### Mean over {len(shapes)} shapes, r = {radius:g} (normals: RMS degrees; curvatures: RMSE)\n")
        print("| sigma | method | normals | kmin | kmax | edge % (max over shapes) | published best (r = 0.1): normals / kmin / kmax |")
        print("|---|---|---|---|---|---|---|")
        for sigma in sigmas:
            published = PUBLISHED.get(sigma, ("", "", ""))
            for m, method in enumerate(methods):
                normals = mean_of(rows, "normal_rms", sigma=sigma, r=radius, method=method)
                kmin = mean_of(rows, "kmin_rmse", sigma=sigma, r=radius, method=method)
                kmax = mean_of(rows, "kmax_rmse", sigma=sigma, r=radius, method=method)
                edges = [row["edge_percent"] for row in rows
                         if row["method"] == method and row["sigma"] == sigma and row["r"] == radius and "edge_percent" in row]
                edge_text = f"{np.mean(edges):.2f} ({np.max(edges):.2f})" if edges else ""
                anchor = " / ".join(published) if m == 0 and radius == 0.1 else ""
                print(f"| {sigma:g} | {method} | {normals:.3g} | {kmin:.3g} | {kmax:.3g} | {edge_text} | {anchor} |")
        print(f"\n### Per shape, r = {radius:g}: normals RMS degrees (vcm / pca / jet)\n")
        print("| shape | " + " | ".join(f"sigma {s:g}" for s in sigmas) + " |")
        print("|---|" + "---|" * len(sigmas))
        for shape in shapes:
            cells = []
            for sigma in sigmas:
                cells.append(" / ".join(f"{mean_of(rows, 'normal_rms', shape=shape, sigma=sigma, r=radius, method=m):.3g}"
                                        for m in methods))
            print(f"| {shape} | " + " | ".join(cells) + " |")
    if 0.1 in radii:
        print("\n### Targets at r = 0.1 (issue: at or below the best published row; sigma = 0: normals <= PCA, "
              "curvatures <= 2x jet)\n")
        for sigma in sigmas:
            if sigma not in BEST:
                continue
            target = BEST[sigma]
            got = [mean_of(rows, key, sigma=sigma, r=0.1, method="vcm") for key in ("normal_rms", "kmin_rmse", "kmax_rmse")]
            verdict = ", ".join(f"{name} {g:.3g} {'<=' if g <= t else '>'} {t:g}"
                                for name, g, t in zip(("normals", "kmin", "kmax"), got, target))
            print(f"- sigma {sigma:g}: {verdict}")


if __name__ == "__main__":
    main()
