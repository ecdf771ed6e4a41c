"""The Python client and the C++ CLI, given the same file and options, get the same conversion from the server."""

import json
import subprocess

import meshio
import numpy as np
import pytest

import quadify

# (CLI arguments, Client.convert arguments): the same request spelt both ways.
_CASES = [
    (["--field", "boundary"], {}),
    (["--field", "uniform:30", "--pairing", "repair"], {"field": quadify.Uniform(30), "pairing": "repair"}),
    (["--field", "boundary:laplace", "--weight", "0.8", "--averaging", "paper"],
     {"field": "boundary:laplace", "weight": 0.8, "averaging": "paper"}),
    (["--field", "uniform:-15", "--all-quad", "--smooth", "3", "--smoothing", "laplacian"],
     {"field": {"kind": "uniform", "degrees": -15}, "all_quad": True, "smoothing_iterations": 3,
      "smoothing": "laplacian"}),
]


def _cells(points, cells):
    """Each element as the coordinates of its corners in order, so that the two outputs compare without
    assuming the same vertex numbering."""
    return sorted(tuple(map(tuple, np.round(points[cell][:, :2], 9))) for cell in cells)


@pytest.mark.parametrize("cli_args,options", _CASES, ids=[" ".join(c) for c, _ in _CASES])
@pytest.mark.parametrize("mesh_name", ["plate_hole.msh", "annulus.msh"])
def test_same_elements_and_metrics_as_the_cli(server, client, cli, data_dir, tmp_path, mesh_name, cli_args, options):
    source = data_dir / mesh_name
    subprocess.run([cli, "convert", source, "-o", tmp_path / "out.msh", "--server", server.address,
                    "--metrics-json", tmp_path / "m.json", *cli_args], check=True, capture_output=True, timeout=60)
    expected = meshio.read(tmp_path / "out.msh")
    expected_metrics = json.loads((tmp_path / "m.json").read_text())

    mesh = meshio.read(source)
    result = client.convert(mesh.points[:, :2], mesh.cells_dict["triangle"], **options)

    assert _cells(result.vertices, result.quads) == _cells(expected.points, expected.cells_dict.get("quad", []))
    assert _cells(result.vertices, result.triangles) == \
        _cells(expected.points, expected.cells_dict.get("triangle", []))
    for ours, theirs in [("quads", "quads"), ("triangles", "triangles"), ("mean_e_g", "e_g"), ("mean_e_d", "e_d"),
                         ("e_t", "e_t"), ("min_scaled_jacobian", "min_scaled_jacobian")]:
        assert result.metrics[ours] == pytest.approx(expected_metrics[theirs], rel=1e-12, abs=1e-15), ours
