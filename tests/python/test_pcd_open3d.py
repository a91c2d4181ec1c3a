"""tests/python/test_pcd_open3d.py — Open3D reads vcm's .pcd output, normals included.

Runs the built CLI (VCM_CLI, default build/vcm, relative to the repository root) on
examples/data/fandisk.xyz twice, once to .pcd (binary, then --ascii) and once to .ply, reads
each with Open3D (python3-open3d) and checks that the .pcd cloud has normals and that its points
and normals are the .ply's rounded to float32, as vcm writes x y z and normal_x normal_y normal_z
in PCD (TYPE F SIZE 4, what PCL's point types and Open3D read). Skipped where open3d or numpy
cannot be imported.
"""

import os
import pathlib
import subprocess

import pytest

np = pytest.importorskip("numpy")
o3d = pytest.importorskip("open3d")

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = pathlib.Path(os.environ.get("VCM_CLI", ROOT / "build" / "vcm"))
if not CLI.is_absolute():
    CLI = ROOT / CLI
CLOUD = ROOT / "examples" / "data" / "fandisk.xyz"


def run_estimate(output, *options):
    """vcm estimate fandisk.xyz -o OUTPUT [options]; fails the test with stderr on an error."""
    if not CLI.exists():
        pytest.fail(f"the vcm program is not built at {CLI} (set VCM_CLI)")
    result = subprocess.run(
        [str(CLI), "estimate", str(CLOUD), "-o", str(output), *options],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr


@pytest.fixture(scope="module")
def ply_reference(tmp_path_factory):
    """Points and normals of the .ply output, as Open3D reads them (doubles)."""
    path = tmp_path_factory.mktemp("ply") / "fandisk.ply"
    run_estimate(path)
    cloud = o3d.io.read_point_cloud(str(path))
    assert cloud.has_normals()
    return np.asarray(cloud.points), np.asarray(cloud.normals)


@pytest.mark.parametrize("options", [(), ("--ascii",)], ids=["binary", "ascii"])
def test_open3d_reads_pcd_output_with_normals(tmp_path, ply_reference, options):
    path = tmp_path / "fandisk.pcd"
    run_estimate(path, *options)
    header = path.read_bytes()[:1024].decode("ascii", errors="replace")
    assert "FIELDS x y z normal_x normal_y normal_z " in header
    assert ("DATA ascii\n" if options else "DATA binary\n") in header

    cloud = o3d.io.read_point_cloud(str(path))
    points, normals = ply_reference
    assert cloud.has_normals()
    assert len(cloud.points) == len(points) == 20000
    # Compared as float32: binary F 4 values are those floats; ASCII ones are their shortest
    # text, which Open3D parses as doubles and which rounds back to the same floats.
    np.testing.assert_array_equal(np.asarray(cloud.points).astype(np.float32), points.astype(np.float32))
    np.testing.assert_array_equal(np.asarray(cloud.normals).astype(np.float32), normals.astype(np.float32))
    lengths = np.linalg.norm(np.asarray(cloud.normals), axis=1)
    np.testing.assert_allclose(lengths, 1.0, atol=1e-6)
