#!/usr/bin/env python3
"""Plot error against time for the two Monte-Carlo VCM estimators (bench/bench_monte_carlo.cpp).

Usage: monte_carlo_plot.py RESULTS.csv SUMMARY.txt FIGURE.png FRAGMENT.md
RESULTS.csv: estimator,parameter,seconds,relative_error (stdout of the bench);
SUMMARY.txt: its stderr (the fitted constant and the times to 1%), copied into the fragment.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> None:
    results, summary, figure, fragment = sys.argv[1:5]
    runs = {"fig3": [], "rays": []}
    with open(results, newline="") as handle:
        for row in csv.DictReader(handle):
            runs[row["estimator"]].append((float(row["parameter"]), float(row["seconds"]), float(row["relative_error"])))
    labels = {"fig3": "Fig. 3 (paper), N/#P steps per point", "rays": "rays + control variate, M rays per point"}
    plt.figure(figsize=(6.4, 4.4))
    for name, points in runs.items():
        xs = [p[1] for p in points]
        ys = [p[2] for p in points]
        plt.loglog(xs, ys, "o-", label=labels[name])
        for parameter, x, y in points:
            plt.annotate(f"{parameter:g}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
    plt.axhline(0.01, color="gray", linestyle=":", linewidth=1)
    plt.xlabel("time (s)")
    plt.ylabel("relative error of V against compute_vcm")
    plt.title("5k points on the unit sphere, R = 0.3")
    plt.legend(fontsize=8)
    plt.grid(True, which="both", linewidth=0.3)
    plt.tight_layout()
    plt.savefig(figure, dpi=120)

    with open(summary) as handle:
        summary_lines = [line.rstrip() for line in handle if line.strip() and line.strip() != "done"]
    with open(fragment, "w") as out:
        out.write("## Monte-Carlo VCM: Fig. 3 against the ray estimator\n\n")
        out.write("`bash scripts/experiments/monte_carlo.sh` (bench/bench_monte_carlo.cpp): 5,000 points uniformly on the\n")
        out.write("unit sphere (seed 2011), R = 0.3, error √(Σ‖V̂ − V‖²_F / Σ‖V‖²_F) against the exact `compute_vcm`.\n")
        out.write("Fig. 3 with N = (N/#P)·#P steps; the ray estimator with M certified rays and 16 M control-variate rays\n")
        out.write("per point (docs/method.md, \"Monte-Carlo VCM\").\n\n")
        out.write("![error against time](../figures/monte_carlo_convergence.png)\n\n")
        out.write("| estimator | parameter | seconds | relative error |\n|---|---|---|---|\n")
        for name, points in runs.items():
            for parameter, seconds, error in points:
                out.write(f"| {name} | {parameter:g} | {seconds:.3f} | {error:.4g} |\n")
        out.write("\n```\n" + "\n".join(summary_lines) + "\n```\n")
        paper = runs["fig3"]
        if paper and paper[-1][2] > 0.01:
            _, seconds, error = paper[-1]
            out.write(f"\nFig. 3 does not reach 1% within the runs; with its 1/√N law from the last run it would\n")
            out.write(f"take {seconds * (error / 0.01) ** 2:.0f} s (the line above extrapolates the last two runs instead).\n")
        out.write("Timed with all cores of the machine that ran the script (the numbers above: 2 shared cores).\n")


if __name__ == "__main__":
    main()
