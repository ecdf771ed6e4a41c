"""convert_meshio keeps cell data, regions and tagged lines; the example script runs end to end."""

import os
import subprocess
import sys
from pathlib import Path

import meshio
import numpy as np
import pytest

import quadify


def _triangle_data(mesh, key):
    return np.concatenate([d for block, d in zip(mesh.cells, mesh.cell_data[key]) if block.type == "triangle"])


def _block_data(mesh, cell_type, key):
    (data,) = [d for block, d in zip(mesh.cells, mesh.cell_data[key]) if block.type == cell_type]
    return data


def test_cell_data_follows_the_source_triangles(client, data_dir):
    mesh = meshio.read(data_dir / "two_regions.msh")  # two physical surfaces, physical lines between them
    out = quadify.convert_meshio(mesh, client, pairing="repair")
    result = out.quadify
    physical, geometrical = _triangle_data(mesh, "gmsh:physical"), _triangle_data(mesh, "gmsh:geometrical")
    assert len(np.unique(physical)) == 2
    for key, values in (("gmsh:physical", physical), ("gmsh:geometrical", geometrical)):
        np.testing.assert_array_equal(_block_data(out, "quad", key), values[result.quad_sources[:, 0]])
        np.testing.assert_array_equal(_block_data(out, "quad", key), values[result.quad_sources[:, 1]])
        if len(result.triangles):
            np.testing.assert_array_equal(_block_data(out, "triangle", key), values[result.triangle_sources])
    # the physical lines come back as the tagged edges, with their tags
    lines_in = {tuple(sorted(e)): tag for block, tags in zip(mesh.cells, mesh.cell_data["gmsh:physical"])
                if block.type == "line" for e, tag in zip(block.data.tolist(), tags.tolist())}
    lines_out = {tuple(sorted(e)): tag for e, tag in zip(out.cells_dict["line"].tolist(),
                                                         _block_data(out, "line", "gmsh:physical").tolist())}
    assert lines_out == lines_in
    np.testing.assert_array_equal(out.points, mesh.points)  # 3D points with z = 0 stay 3D
    assert out.field_data == mesh.field_data


def test_all_quad_output_is_quads_only_and_written(client, data_dir, tmp_path):
    mesh = meshio.read(data_dir / "plate_hole.msh")
    out = quadify.convert_meshio(mesh, client, all_quad=True)
    assert [block.type for block in out.cells] == ["quad"]
    assert len(out.points) > len(mesh.points) and not out.point_data  # split vertices: no point data to keep
    out.write(tmp_path / "out.vtu")
    back = meshio.read(tmp_path / "out.vtu")
    assert len(back.cells_dict["quad"]) == out.quadify.metrics["quads"]


def test_meshes_with_other_cells_are_value_errors(client, data_dir):
    mesh = meshio.read(data_dir / "mixed_quads.msh")  # as the CLI: conversion takes triangles only
    with pytest.raises(ValueError, match="the mesh has 79 quad cells"):
        quadify.convert_meshio(mesh, client)
    lines_only = meshio.Mesh(np.zeros((2, 2)), [("line", np.array([[0, 1]]))])
    with pytest.raises(ValueError, match="no triangle cells"):
        quadify.convert_meshio(lines_only, client)


def test_the_example_script_converts_the_plate(server, tmp_path):
    repo = Path(os.environ.get("QUADIFY_REPO", Path(__file__).resolve().parents[2]))
    output = tmp_path / "plate.vtu"
    run = subprocess.run([sys.executable, repo / "examples" / "convert_with_python.py", repo / "examples" /
                          "plate_with_hole.msh", output, "--server", server.address],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    converted = meshio.read(output)
    source = meshio.read(repo / "examples" / "plate_with_hole.msh")
    quads = len(converted.cells_dict["quad"])
    triangles = len(converted.cells_dict.get("triangle", []))
    assert 2 * quads + triangles == len(source.cells_dict["triangle"])
    assert f"{quads} quads, {triangles} triangles" in run.stdout
