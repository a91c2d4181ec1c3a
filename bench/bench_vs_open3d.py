#!/usr/bin/python3
"""Open3D's PCA normals on a point-cloud file: the job of `vcm estimate --normals-only`, for
bench/bench_scaling.sh's side-by-side timing (docs/benchmarks.md, "vcm against Open3D").

Reads INPUT (any format Open3D reads: .ply, .xyz, .pcd), estimates the normals with
estimate_normals(KDTreeSearchParamKNN(K)) (Open3D's PCA of the K nearest neighbours, on all cores
through OpenMP; unoriented), writes OUTPUT (x y z nx ny nz, binary PLY), and prints the stages'
wall times on stderr:
    open3d: N points, read 0.123 s, normals 0.456 s, write 0.078 s, total 0.657 s
The process's own start (Python and Open3D's import, about half a second) is not in "total"; an
outer timer (hyperfine, /usr/bin/time) sees it, as it sees vcm's start.

    strip INPUT OUTPUT      writes x y z only (binary PLY, doubles): the clouds of the benchmark
                            without `vcm sample`'s ground-truth columns, read alike by both programs

Usage: bench/bench_vs_open3d.py INPUT OUTPUT [--knn 30]
       bench/bench_vs_open3d.py strip INPUT OUTPUT
Needs Debian's python3-open3d (apt-get install python3-open3d), run with /usr/bin/python3.
"""
import argparse
import sys
import time


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "strip":
        parser = argparse.ArgumentParser(prog="bench_vs_open3d.py strip")
        parser.add_argument("input")
        parser.add_argument("output")
        arguments = parser.parse_args(sys.argv[2:])
        import open3d as o3d

        cloud = o3d.io.read_point_cloud(arguments.input)
        if len(cloud.points) == 0:
            sys.exit(f"bench_vs_open3d.py: no points read from {arguments.input}")
        stripped = o3d.geometry.PointCloud(cloud.points)
        if not o3d.io.write_point_cloud(arguments.output, stripped, write_ascii=False):
            sys.exit(f"bench_vs_open3d.py: cannot write {arguments.output}")
        return

    parser = argparse.ArgumentParser(description="Open3D PCA normals (KNN) on a file, timed by stage")
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--knn", type=int, default=30, help="neighbours of the PCA (default 30)")
    arguments = parser.parse_args()
    import open3d as o3d

    started = time.perf_counter()
    cloud = o3d.io.read_point_cloud(arguments.input)
    read_done = time.perf_counter()
    if len(cloud.points) == 0:
        sys.exit(f"bench_vs_open3d.py: no points read from {arguments.input}")
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(arguments.knn))
    normals_done = time.perf_counter()
    if not o3d.io.write_point_cloud(arguments.output, cloud, write_ascii=False):
        sys.exit(f"bench_vs_open3d.py: cannot write {arguments.output}")
    written = time.perf_counter()
    print(f"open3d: {len(cloud.points)} points, read {read_done - started:.3f} s, "
          f"normals {normals_done - read_done:.3f} s, write {written - normals_done:.3f} s, "
          f"total {written - started:.3f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
