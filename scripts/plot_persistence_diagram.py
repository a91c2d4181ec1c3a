#!/usr/bin/env python3
"""Plots the persistence diagram written by `vcm segment --diagram FILE.csv` as a PNG: one point
(birth, death) per peak of g, the diagonal, the line death = birth − τ when τ is given (peaks
below it keep their own segment), and the peaks that never die on a row below the axis.

Usage: plot_persistence_diagram.py DIAGRAM.csv OUTPUT.png [TAU]
Needs numpy and matplotlib (Debian: python3-matplotlib); installs nothing.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    diagram = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
    tau = float(sys.argv[3]) if len(sys.argv) == 4 else None
    birth, death = np.atleast_1d(diagram["birth"]), np.atleast_1d(diagram["death"])
    finite = np.isfinite(death) & np.isfinite(birth)
    top = max(birth[np.isfinite(birth)].max(initial=0.0), 1e-12)
    fig, axis = plt.subplots(figsize=(5, 5))
    axis.plot([0, top], [0, top], "k-", lw=0.7)
    if tau is not None:
        axis.plot([tau, top], [0, top - tau], "b--", lw=0.7, label=f"death = birth − τ (τ = {tau:g})")
    axis.scatter(birth[finite], death[finite], s=10, c="tab:red", label=f"{finite.sum()} peaks (birth, death)")
    essential = np.isinf(death)
    axis.scatter(np.where(np.isfinite(birth[essential]), birth[essential], top), np.full(essential.sum(), -0.05 * top),
                 marker="^", s=20, c="tab:green", label=f"{essential.sum()} never die (one per component)")
    axis.set_xlabel("birth: g at the peak")
    axis.set_ylabel("death: g where it meets an older segment")
    axis.set_title("persistence diagram of g (vcm segment)")
    axis.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
