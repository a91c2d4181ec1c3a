#!/usr/bin/python3
"""A large LiDAR-like scene written straight to disk, for bench/bench_out_of_core.sh.

    bench/make_scene.py POINTS OUTPUT.ply [--seed S]

The scene is a row of 100 m x 100 m blocks of one million points each (about 100 points a square
metre, a 0.1 m spacing, as an airborne or mobile scan): rolling terrain, box buildings (walls and
flat roofs with their sharp edges), tree crowns (points scattered through a volume, as foliage
returns), Gaussian noise of 1 cm on every coordinate, and coordinates in metres far from the
origin (UTM-like: x near 500 000, y near 4 000 000). Each block is generated and written on its
own, so memory stays at one block whatever POINTS is; the same seed gives the same file. Output:
binary little-endian PLY, double x y z (24 bytes a point).
"""
import argparse
import sys

import numpy as np

BLOCK_POINTS = 1_000_000
BLOCK_SIZE = 100.0  # metres
ORIGIN = np.array([500_000.0, 4_000_000.0, 100.0])
NOISE = 0.01


def terrain(x, y):
    return 2.0 * np.sin(x / 37.0) * np.cos(y / 23.0) + 0.5 * np.sin(x / 7.0 + y / 11.0)


def block(index, count, rng):
    """`count` points of block `index`, in block-local metres shifted by the block's place."""
    x0 = index * BLOCK_SIZE
    n_ground, n_building = int(0.55 * count), int(0.30 * count)
    n_tree = count - n_ground - n_building
    # Buildings: 6 boxes per block, footprints 12-30 m, heights 6-20 m, points by area.
    boxes = []
    for _ in range(6):
        w, d, h = rng.uniform(12, 30), rng.uniform(12, 30), rng.uniform(6, 20)
        cx, cy = rng.uniform(x0 + 18, x0 + BLOCK_SIZE - 18), rng.uniform(18, BLOCK_SIZE - 18)
        boxes.append((cx - w / 2, cy - d / 2, w, d, h))
    # Ground outside the footprints: drawn, filtered, drawn again until there are enough.
    gx, gy = np.empty(0), np.empty(0)
    while gx.size < n_ground:
        x, y = rng.uniform(x0, x0 + BLOCK_SIZE, n_ground), rng.uniform(0, BLOCK_SIZE, n_ground)
        outside = np.ones(x.size, bool)
        for bx, by, w, d, _ in boxes:
            outside &= ~((x > bx) & (x < bx + w) & (y > by) & (y < by + d))
        gx, gy = np.concatenate([gx, x[outside]]), np.concatenate([gy, y[outside]])
    gx, gy = gx[:n_ground], gy[:n_ground]
    parts = [np.column_stack([gx, gy, terrain(gx, gy)])]
    # Walls and roofs.
    areas = np.array([2 * (w + d) * h + w * d for _, _, w, d, h in boxes])
    per_box = rng.multinomial(n_building, areas / areas.sum())
    for (bx, by, w, d, h), m in zip(boxes, per_box):
        base = terrain(bx + w / 2, by + d / 2)
        roof = int(m * w * d / (2 * (w + d) * h + w * d))
        rx, ry = rng.uniform(bx, bx + w, roof), rng.uniform(by, by + d, roof)
        parts.append(np.column_stack([rx, ry, np.full(roof, base + h)]))
        walls = m - roof
        t = rng.uniform(0, 2 * (w + d), walls)
        z = rng.uniform(base, base + h, walls)
        wx = np.where(t < w, bx + t, np.where(t < w + d, bx + w, np.where(t < 2 * w + d, bx + (2 * w + d - t), bx)))
        wy = np.where(t < w, by, np.where(t < w + d, by + (t - w), np.where(t < 2 * w + d, by + d, by + (2 * (w + d) - t))))
        parts.append(np.column_stack([wx, wy, z]))
    # Tree crowns: 40 balls of radius 2-4 m, 3-8 m above the ground, filled.
    crowns = 40
    centres = np.column_stack([rng.uniform(x0 + 3, x0 + BLOCK_SIZE - 3, crowns), rng.uniform(3, BLOCK_SIZE - 3, crowns)])
    radii = rng.uniform(2, 4, crowns)
    heights = terrain(centres[:, 0], centres[:, 1]) + rng.uniform(3, 8, crowns)
    which = rng.integers(0, crowns, n_tree)
    direction = rng.normal(size=(n_tree, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    radius = radii[which] * rng.uniform(0, 1, n_tree) ** (1 / 3)
    parts.append(np.column_stack([centres[which], heights[which]]) + direction * radius[:, None])
    points = np.concatenate(parts)
    points += rng.normal(scale=NOISE, size=points.shape)
    rng.shuffle(points)  # scanners interleave; the file's order is not spatial
    assert len(points) == count
    return points + ORIGIN


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("points", type=int)
    parser.add_argument("output")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    if args.points < 4:
        sys.exit("make_scene.py: POINTS must be at least 4")
    with open(args.output, "wb") as out:
        out.write(f"ply\nformat binary_little_endian 1.0\ncomment vcm bench/make_scene.py seed {args.seed}\n"
                  f"element vertex {args.points}\nproperty double x\nproperty double y\nproperty double z\n"
                  "end_header\n".encode())
        left, index = args.points, 0
        while left > 0:
            count = min(left, BLOCK_POINTS)
            rng = np.random.default_rng([args.seed, index])
            points = block(index, BLOCK_POINTS, rng)[:count]
            out.write(np.ascontiguousarray(points, dtype="<f8").tobytes())
            left -= count
            index += 1


if __name__ == "__main__":
    main()
