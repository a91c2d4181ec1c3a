"""The Python module `vcm` against the `vcm` program: the same values bit for bit, the CLI's error
messages, results that do not depend on the thread count or on the array's layout, and Ctrl-C.

Run: PYTHONPATH=build/python VCM_CLI=build/vcm /usr/bin/python3 -m pytest tests/python
(CTest runs it as python_suite with those two set).
"""
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import vcm

ROOT = Path(__file__).resolve().parents[2]
CLI = os.environ.get("VCM_CLI", str(ROOT / "build" / "vcm"))
FANDISK = ROOT / "examples" / "data" / "fandisk.xyz"


def run_cli(*arguments):
    """Runs the vcm program; returns (exit code, stderr)."""
    completed = subprocess.run([CLI, *map(str, arguments)], capture_output=True, text=True)
    return completed.returncode, completed.stderr


def sphere(count, seed=1, noise=0.0):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(count, 3))
    points /= np.linalg.norm(points, axis=1)[:, None]
    return points + noise * rng.normal(size=points.shape)


@pytest.fixture(scope="module")
def fandisk():
    return np.loadtxt(FANDISK)


def cli_bytes(tmp_path, input_path, *options, command="estimate", suffix=".ply"):
    output = tmp_path / f"cli{suffix}"
    code, stderr = run_cli(command, input_path, "-o", output, *options)
    assert code == 0, stderr
    return output.read_bytes()


def module_bytes(tmp_path, points, result, suffix=".ply"):
    output = tmp_path / f"module{suffix}"
    vcm.write(str(output), points, result)
    return output.read_bytes()


@pytest.mark.parametrize(
    "cli_options, keywords",
    [
        ((), {}),
        (("-R", 0.2, "-r", 0.05, "--raw-vcm"), dict(offset_radius=0.2, convolution_radius=0.05, raw_vcm=True)),
        (("--kernel", "hat", "--curvature", "vcm", "--min-angle", 45), dict(kernel="hat", curvature="vcm", min_angle=45)),
        (("--kernel", "knn", "-k", 30, "--edges-only", "-T", 0.05), dict(kernel="knn", k=30, edges_only=True, threshold=0.05)),
        (("--normals-only",), dict(normals_only=True)),
        (("--robust", 20, "-r", 0.06), dict(robust=20, convolution_radius=0.06)),
        (("--tile-points", 4000), dict(tile_points=4000)),
    ],
    ids=["defaults", "large-R-raw", "hat-vcm", "knn-edges-only", "normals-only", "robust", "tiles"],
)
def test_estimate_equals_the_cli_bit_for_bit(tmp_path, fandisk, cli_options, keywords):
    result = vcm.estimate(fandisk, **keywords)
    assert module_bytes(tmp_path, fandisk, result) == cli_bytes(tmp_path, FANDISK, *cli_options)


def test_columns_are_the_cli_columns_in_order(tmp_path, fandisk):
    result = vcm.estimate(fandisk)
    output = tmp_path / "cli.csv"
    assert run_cli("estimate", FANDISK, "-o", output)[0] == 0
    header = output.read_text().split("\n", 1)[0].split(",")
    arrays = [key for key, value in result.items() if isinstance(value, np.ndarray) and value.ndim == 1]
    assert arrays == header
    table = np.loadtxt(output, delimiter=",", skiprows=1)
    for column, name in enumerate(header):
        np.testing.assert_array_equal(result[name], table[:, column], err_msg=name)
    assert result["edge"].dtype == np.int32
    assert result["normals"].shape == (len(fandisk), 3)
    np.testing.assert_array_equal(result["normals"][:, 1], result["ny"])
    np.testing.assert_array_equal(result["principal_directions"][:, 1, 2], result["d2z"])
    np.testing.assert_array_equal(result["edge_directions"][:, 0], result["ex"])
    assert result["offset_radius"] > 0 and result["convolution_radius"] >= result["offset_radius"]


def test_planar_and_monte_carlo_equal_the_cli(tmp_path):
    rng = np.random.default_rng(2)
    angles = rng.uniform(0, 2 * np.pi, 400)
    circle = np.c_[np.cos(angles), np.sin(angles)]
    path = tmp_path / "circle.csv"
    np.savetxt(path, circle, delimiter=",", header="x,y", comments="")
    result = vcm.estimate(circle)
    assert list(result)[:9] == ["x", "y", "nx", "ny", "l1", "l2", "k", "edge_score", "corner"]
    assert module_bytes(tmp_path, circle, result) == cli_bytes(tmp_path, path, "--dimension", 2)
    cloud = sphere(600, seed=4)
    path3 = tmp_path / "sphere.xyz"
    np.savetxt(path3, cloud, fmt="%.17g")
    result = vcm.estimate(cloud, method="monte-carlo", samples=16, seed=3)
    assert module_bytes(tmp_path, cloud, result) == cli_bytes(
        tmp_path, path3, "--method", "monte-carlo", "--samples", 16, "--seed", 3)


def test_segment_equals_the_cli(tmp_path, fandisk):
    result = vcm.segment(fandisk)
    assert result["label"].dtype == np.int32
    assert result["segment_count"] == result["label"].max() + 1
    assert module_bytes(tmp_path, fandisk, result) == cli_bytes(tmp_path, FANDISK, command="segment")
    knn = vcm.segment(fandisk, knn_graph=8, persistence=0.01, distance_cap=float("inf"), min_size=20)
    assert module_bytes(tmp_path, fandisk, knn) == cli_bytes(
        tmp_path, FANDISK, "--knn-graph", 8, "--persistence", 0.01, "--distance-cap", "inf", "--min-size", 20,
        command="segment")


@pytest.mark.parametrize(
    "cli_options, keywords",
    [
        (("-R", -1), dict(offset_radius=-1)),
        (("-r", 0), dict(convolution_radius=0)),
        (("--kernel", "foo"), dict(kernel="foo")),
        (("--method", "x"), dict(method="x")),
        (("--curvature", "z"), dict(curvature="z")),
        (("--robust", 1), dict(robust=1)),
        (("-k", 0), dict(k=0)),
    ],
    ids=["offset-radius", "convolution-radius", "kernel", "method", "curvature", "robust", "k"],
)
def test_bad_options_raise_the_cli_message(tmp_path, fandisk, cli_options, keywords):
    code, stderr = run_cli("estimate", FANDISK, "-o", tmp_path / "x.ply", *cli_options)
    assert code == 1
    cli_message = stderr.splitlines()[0].removeprefix("vcm: ")
    with pytest.raises(ValueError) as raised:
        vcm.estimate(fandisk[:100], **keywords)
    assert str(raised.value) == cli_message


def test_bad_arrays_raise_value_errors(tmp_path):
    good = sphere(100)
    with pytest.raises(ValueError, match=r"points: expected an \(N, 3\) array, got shape \(100,\)"):
        vcm.estimate(good[:, 0])
    with pytest.raises(ValueError, match=r"got shape \(100, 1\)"):
        vcm.estimate(good[:, :1])
    with pytest.raises(ValueError, match="real numbers"):
        vcm.estimate(np.array([["a", "b", "c"]] * 10))
    with pytest.raises(ValueError, match="points: 3 points, at least 4 are needed"):
        vcm.estimate(good[:3])
    # The CLI's message for a file with fewer than 4 points, without the file name.
    small = tmp_path / "small.xyz"
    np.savetxt(small, good[:3])
    assert run_cli("estimate", small, "-o", tmp_path / "x.ply")[1].strip().endswith("3 points, at least 4 are needed")
    for bad in (np.nan, np.inf):
        cloud = good.copy()
        cloud[7, 1] = bad
        with pytest.raises(ValueError, match=r"points: row 7: coordinate is not finite"):
            vcm.estimate(cloud)
    with pytest.raises(ValueError, match="--normals-only excludes --edges-only"):
        vcm.estimate(good, normals_only=True, edges_only=True)
    with pytest.raises(vcm.InputError, match="no_such_file.xyz"):
        vcm.read(str(tmp_path / "no_such_file.xyz"))


def test_results_do_not_depend_on_the_thread_count():
    cloud = sphere(6000, noise=0.003)
    one = vcm.estimate(cloud, threads=1)
    two = vcm.estimate(cloud, threads=2)
    for name in ("nx", "l1", "edge_score", "k1", "k2", "edge", "corner", "boundary"):
        np.testing.assert_array_equal(one[name], two[name], err_msg=name)


def test_array_layouts_give_the_same_estimates():
    cloud = sphere(3000, noise=0.002)
    reference = vcm.estimate(cloud)
    fortran = vcm.estimate(np.asfortranarray(cloud))
    strided = vcm.estimate(np.repeat(cloud, 2, axis=1)[:, ::2])  # a view with a column stride of 16 bytes
    for other in (fortran, strided):
        np.testing.assert_array_equal(other["nx"], reference["nx"])
        np.testing.assert_array_equal(other["k1"], reference["k1"])
    single = cloud.astype(np.float32)
    np.testing.assert_array_equal(vcm.estimate(single)["nx"], vcm.estimate(single.astype(np.float64))["nx"])
    grid = np.stack(np.meshgrid(np.arange(12), np.arange(12), [0, 1]), axis=-1).reshape(-1, 3)
    np.testing.assert_array_equal(vcm.estimate(grid)["nz"], vcm.estimate(grid.astype(float))["nz"])


def test_normals_are_radial_on_a_sphere():
    cloud = sphere(4000)
    result = vcm.estimate(cloud)
    cosines = np.abs(np.sum(result["normals"] * cloud, axis=1))
    assert np.degrees(np.arccos(np.clip(cosines, 0, 1))).max() < 2.0
    assert result["edge"].sum() == 0


def test_read_and_write_round_trip(tmp_path):
    cloud = sphere(500)
    result = vcm.estimate(cloud)
    result["my_field"] = np.arange(len(cloud), dtype=np.int64)
    path = tmp_path / "out.ply"
    vcm.write(str(path), cloud, result)
    back = vcm.read(str(path))
    np.testing.assert_array_equal(back["points"], cloud)
    np.testing.assert_array_equal(back["nx"], result["nx"])
    np.testing.assert_array_equal(back["my_field"], np.arange(len(cloud)))
    with pytest.raises(ValueError, match="values for 500 points"):
        vcm.write(str(tmp_path / "bad.ply"), cloud, {"nx": np.zeros(3)})
    assert not (tmp_path / "bad.ply").exists()


def test_progress_is_reported_and_an_exception_in_it_stops_the_run():
    stages = []
    vcm.estimate(sphere(2000), progress=lambda stage, done, total: stages.append((stage, done, total)))
    assert ("voronoi cells", 2000, 2000) in stages and any(stage == "convolution" for stage, _, _ in stages)

    def stop(stage, done, total):
        raise RuntimeError("stopped at " + stage)

    with pytest.raises(RuntimeError, match="stopped at voronoi cells"):
        vcm.estimate(sphere(2000), progress=stop)


def test_ctrl_c_interrupts_a_long_run():
    cloud = sphere(150_000, noise=0.001)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vcm.estimate(cloud, threads=1)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 5.0  # the whole run takes several times longer


def test_estimate_file_equals_the_cli_out_of_core_and_leaves_nothing(tmp_path):
    summary = vcm.estimate_file(str(FANDISK), str(tmp_path / "module.ply"), tile_points=4000, chunk_points=5000)
    assert summary["point_count"] == len(np.loadtxt(FANDISK)) and summary["tile_count"] >= 2
    code, stderr = run_cli("estimate", FANDISK, "-o", tmp_path / "cli.ply", "--out-of-core", "--tile-points", 4000)
    assert code == 0, stderr
    # The CLI's chunks are of its own size; the tiles, and so the bytes, are the same.
    assert (tmp_path / "module.ply").read_bytes() == (tmp_path / "cli.ply").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cli.ply", "module.ply"]
    with pytest.raises(ValueError, match="knn"):
        vcm.estimate_file(str(FANDISK), str(tmp_path / "knn.ply"), kernel="knn")
    with pytest.raises(vcm.InputError, match="missing.ply"):
        vcm.estimate_file(str(tmp_path / "missing.ply"), str(tmp_path / "out.ply"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cli.ply", "module.ply"]


def test_help_shows_the_docstring():
    assert "offset_radius" in vcm.estimate.__doc__ and "ValueError" in vcm.estimate.__doc__
    assert vcm.__version__.count(".") == 2


def test_open3d_example_writes_normals_and_colours(tmp_path):
    o3d = pytest.importorskip("open3d")
    output = tmp_path / "fandisk_open3d.ply"
    completed = subprocess.run(["/usr/bin/python3", str(ROOT / "examples" / "open3d_normals.py"), str(FANDISK), str(output)],
                               capture_output=True, text=True, env=dict(os.environ))
    assert completed.returncode == 0, completed.stderr
    cloud = o3d.io.read_point_cloud(str(output))
    assert cloud.has_normals() and cloud.has_colors() and len(cloud.points) == 20000
    result = vcm.estimate(np.asarray(cloud.points))
    np.testing.assert_allclose(np.asarray(cloud.normals), result["normals"], atol=1e-12)
    red = np.all(np.isclose(np.asarray(cloud.colors), (0.85, 0.1, 0.1), atol=0.01), axis=1)
    assert red.sum() == int(((result["edge"] == 1) & (result["corner"] == 0)).sum())
