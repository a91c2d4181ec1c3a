#!/usr/bin/env python3
"""Checks vcm's persistence_clustering (ToMATo) against Gudhi's gudhi.clustering.Tomato on the same
graphs and functions: Gudhi gets the graph as a manual neighbour list and the function as a manual
density, vcm gets the same graph and function through bench/segment_tool; the two partitions must
be identical (labels equal, and both number clusters by decreasing birth).

Cases: random geometric graphs with bumpy random functions (several radii, seeds and thresholds,
including vcm's automatic τ), and the real §8 function g (geodesic distance to the features) of
`vcm segment` on a sampled cube, exported with `segment_tool rips` (ties of g broken as vcm
breaks them, then made strict so that both programs see one order), plain and capped at 5 μ as
`vcm segment` clusters it by default (min(g, 5r), with μ = r).

Usage: compare_tomato_gudhi.py BUILD_DIR [EXTRA_SEGMENTED_CLOUD MU ...]
Installs nothing: needs python3-gudhi and python3-numpy (scripts/install-deps.sh).
"""
import os
import subprocess
import sys
import tempfile

import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "experiments"))
from labelings import adjusted_rand_index  # noqa: E402
from gudhi.clustering.tomato import Tomato


def write_graph(path, vertex_count, edges):
    with open(path, "w") as f:
        f.write(f"{vertex_count} {len(edges)}\n")
        np.savetxt(f, edges, fmt="%d")


def read_graph(path):
    with open(path) as f:
        vertex_count, edge_count = map(int, f.readline().split())
        edges = np.loadtxt(f, dtype=np.int64).reshape(edge_count, 2)
    return vertex_count, edges


def vcm_tomato(tool, work, vertex_count, edges, density, tau):
    graph, values, labels = (os.path.join(work, name) for name in ("graph.txt", "density.txt", "labels.txt"))
    write_graph(graph, vertex_count, edges)
    np.savetxt(values, density, fmt="%.17g")
    out = subprocess.run([tool, "cluster", graph, values, "auto" if tau is None else repr(tau), labels],
                         check=True, capture_output=True, text=True).stdout.split()
    return np.loadtxt(labels, dtype=np.int64).reshape(-1), int(out[0]), float(out[1])


def gudhi_tomato(vertex_count, edges, density, tau):
    # Neighbours listed by decreasing density: vcm visits the processed neighbours in processing
    # order, Gudhi in list order; with this order both meet the clusters the same way.
    neighbors = [[] for _ in range(vertex_count)]
    for i, j in edges:
        neighbors[i].append(j)
        neighbors[j].append(i)
    neighbors = [np.array(sorted(n, key=lambda v: -density[v]), dtype=np.int64) for n in neighbors]
    tomato = Tomato(graph_type="manual", density_type="manual", merge_threshold=tau)
    tomato.fit(neighbors, weights=np.asarray(density, dtype=np.float64))
    return np.asarray(tomato.labels_), tomato


def compare(name, tool, work, vertex_count, edges, density, taus):
    failures = 0
    for tau in taus:
        labels, k, used_tau = vcm_tomato(tool, work, vertex_count, edges, density, tau)
        # Gudhi treats merge_threshold=0 as "no threshold" (no merge): the same as vcm's τ = 0
        # when the function has no ties (every prominence > 0).
        gudhi_labels, tomato = gudhi_tomato(vertex_count, edges, density, used_tau)
        same = np.array_equal(labels, gudhi_labels)
        ari = adjusted_rand_index(labels, gudhi_labels)
        print(f"{name:34s} tau={used_tau:<12.6g}{'(auto)' if tau is None else '      '} vertices={vertex_count:<7d} "
              f"edges={len(edges):<8d} K vcm={k:<5d} gudhi={tomato.n_clusters_:<5d} leaves={tomato.n_leaves_:<6d} "
              f"ARI={ari:.6f} {'identical' if same else 'DIFFERENT'}")
        failures += not same
    return failures


def random_case(seed, count, radius):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-1, 1, size=(count, 3))
    bumps = rng.uniform(-1, 1, size=(6, 3))
    density = sum(np.exp(-4 * ((points - b) ** 2).sum(1)) for b in bumps) + 0.05 * rng.uniform(-1, 1, count)
    d2 = ((points[:, None, :] - points[None, :, :]) ** 2).sum(-1)
    i, j = np.nonzero(np.triu(d2 < radius * radius, 1))
    return count, np.stack([i, j], 1), density


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    build = sys.argv[1]
    tool, vcm = os.path.join(build, "bench", "segment_tool"), os.path.join(build, "vcm")
    failures = 0
    with tempfile.TemporaryDirectory() as work:
        for seed, radius in ((1, 0.2), (2, 0.3), (3, 0.15), (4, 0.25)):
            n, edges, density = random_case(seed, 2000, radius)
            failures += compare(f"random graph seed {seed} radius {radius}", tool, work, n, edges, density,
                                (None, 0.0, 0.01, 0.05, 0.2))
        clouds = [(None, None)] + [(sys.argv[k], float(sys.argv[k + 1])) for k in range(2, len(sys.argv) - 1, 2)]
        for cloud, mu in clouds:
            if cloud is None:  # the §8 function of a sampled cube, through the CLI
                sample, cloud, mu = os.path.join(work, "cube.ply"), os.path.join(work, "cube_segment.ply"), 0.12
                subprocess.run([vcm, "sample", "cube", "-n", "20000", "--seed", "3", "-o", sample], check=True, capture_output=True)
                subprocess.run([vcm, "segment", sample, "-o", cloud, "-R", "0.5", "-r", "0.12"], check=True, capture_output=True)
            graph, values = os.path.join(work, "g_graph.txt"), os.path.join(work, "g_density.txt")
            for cap in (None, 5 * mu):
                subprocess.run([tool, "rips", cloud, repr(mu), "geodesic_distance", graph, values] +
                               ([] if cap is None else [repr(cap)]), check=True, capture_output=True)
                n, edges = read_graph(graph)
                density = np.loadtxt(values)
                name = f"{'g' if cap is None else f'min(g, {cap:.3g})'} of {os.path.basename(cloud)} (mu {mu})"
                failures += compare(name, tool, work, n, edges, density, (None, 0.05, 0.3) if cap is None else (None, 0.01, 0.05))
    print("all partitions identical" if failures == 0 else f"{failures} comparisons differ")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
