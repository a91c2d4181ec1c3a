"""Figures of point clouds drawn by `vcm render` (docs/render.md), tiled side by side with titles.

render_tiles(vcm, tiles, out_png): tiles is a list of (ply_path, title, [render options...]); each
cloud is rendered by the vcm program to a PNG of its own, and matplotlib only lays the images out
in one row under their titles.
"""
import os
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def render_tiles(vcm, tiles, out_png, width=640, height=560):
    with tempfile.TemporaryDirectory() as folder:
        images = []
        for k, (ply, title, options) in enumerate(tiles):
            png = os.path.join(folder, f"tile{k}.png")
            subprocess.run([vcm, "render", ply, "-o", png, "--width", str(width), "--height", str(height), *options],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            images.append((plt.imread(png), title))
        fig, axes = plt.subplots(1, len(images), figsize=(width / 110 * len(images), height / 110 + 0.4), squeeze=False)
        for ax, (image, title) in zip(axes[0], images):
            ax.imshow(image)
            ax.set_title(title, fontsize=10)
            ax.set_axis_off()
        plt.tight_layout()
        plt.savefig(out_png, dpi=110)
        plt.close(fig)
