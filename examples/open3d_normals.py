#!/usr/bin/env python3
"""vcm with Open3D: an Open3D cloud in, its normals from vcm and a colouring by sharp edge out.

    PYTHONPATH=build/python /usr/bin/python3 examples/open3d_normals.py examples/data/fandisk.xyz out.ply

Needs python3-open3d (apt-get install python3-open3d). Reads any cloud Open3D reads (.ply, .pcd,
.xyz, ...), writes a .ply with normals and colours (edges red, corners blue, the rest grey) that
Open3D, MeshLab and CloudCompare open; prints the radii vcm chose and the feature counts.
"""
import sys

import numpy as np
import open3d as o3d

import vcm


def main(input_path, output_path):
    cloud = o3d.io.read_point_cloud(input_path)
    if not cloud.has_points():
        sys.exit(f"{input_path}: no points read")
    points = np.asarray(cloud.points)  # an (N, 3) float64 view of Open3D's points
    result = vcm.estimate(points)
    cloud.normals = o3d.utility.Vector3dVector(result["normals"])
    colours = np.full((len(points), 3), 0.7)
    colours[result["edge"] == 1] = (0.85, 0.1, 0.1)
    colours[result["corner"] == 1] = (0.1, 0.2, 0.9)
    cloud.colors = o3d.utility.Vector3dVector(colours)
    if not o3d.io.write_point_cloud(output_path, cloud):
        sys.exit(f"{output_path}: cannot write")
    print(f"R = {result['offset_radius']:.4g} ({result['offset_radius_origin']}), "
          f"r = {result['convolution_radius']:.4g} ({result['convolution_radius_origin']})")
    print(f"{int(result['edge'].sum())} edge and {int(result['corner'].sum())} corner points of {len(points)}; "
          f"wrote {output_path}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
