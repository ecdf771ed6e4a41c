"""The field kinds: each spelling gives the same proto, and each kind reaches the server as meant."""

import math

import numpy as np
import pytest

import quadify
from conftest import grid_mesh
from quadify.fields import field_proto

_POINTS = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]])


@pytest.mark.parametrize("spellings", [
    [quadify.Uniform(30), {"kind": "uniform", "degrees": 30}, "uniform:30"],
    [quadify.Boundary("laplace"), {"kind": "boundary", "method": "laplace"}, "boundary:laplace"],
    [quadify.Boundary(), None, "boundary", {"kind": "boundary"}],
])
def test_every_spelling_gives_the_same_field(spellings):
    protos = [field_proto(spelling, _POINTS) for spelling in spellings]
    assert all(p == protos[0] for p in protos)


def test_uniform_is_a_two_by_two_grid_around_the_points():
    grid = field_proto(quadify.Uniform(30), _POINTS).grid
    margin = 0.01 * math.hypot(4, 2) + 1e-12
    assert (grid.nx, grid.ny) == (2, 2)
    assert (grid.origin_x, grid.origin_y) == pytest.approx((-margin, -margin))
    assert (grid.spacing_x, grid.spacing_y) == pytest.approx((4 + 2 * margin, 2 + 2 * margin))
    np.testing.assert_allclose(np.reshape(grid.directions, (4, 2)),
                               [[math.cos(math.pi / 6), math.sin(math.pi / 6)]] * 4)


def test_samples_and_grid_arrays_reach_the_proto():
    points, directions = np.random.default_rng(3).random((2, 50, 2))
    samples = field_proto(quadify.Samples(points, directions, max_per_cell=4), _POINTS).samples
    np.testing.assert_array_equal(np.reshape(samples.points, (-1, 2)), points)
    np.testing.assert_array_equal(np.reshape(samples.directions, (-1, 2)), directions)
    assert samples.max_samples_per_cell == 4
    grid_directions = np.random.default_rng(4).random((3, 5, 2))
    grid = field_proto(quadify.Grid((1, 2), (0.5, 0.25), grid_directions), _POINTS).grid
    assert (grid.nx, grid.ny, grid.origin_x, grid.origin_y, grid.spacing_x, grid.spacing_y) == (5, 3, 1, 2, 0.5, 0.25)
    np.testing.assert_array_equal(grid.directions, grid_directions.ravel())  # point (i, j) at j·nx + i


@pytest.mark.parametrize("bad,message", [
    ({"kind": "spiral"}, "needs 'kind'"),
    ("samples:foo.csv", "quadify.Samples"),
    (quadify.Samples(np.zeros((3, 2)), np.zeros((2, 2))), "3 points but 2 directions"),
    (quadify.Grid((0, 0), (1, 1), np.zeros((2, 2))), r"\(ny, nx, 2\)"),
    (42, "field must be"),
])
def test_bad_fields_are_named(bad, message):
    with pytest.raises((ValueError, TypeError), match=message):
        field_proto(bad, _POINTS)


def test_samples_of_one_direction_act_as_the_uniform_field(client, data_dir):
    import meshio
    mesh = meshio.read(data_dir / "plate_hole.msh")
    points, triangles = mesh.points[:, :2], mesh.cells_dict["triangle"]
    sample_points = np.random.default_rng(5).uniform(points.min(axis=0), points.max(axis=0), (40, 2))
    direction = (math.cos(math.radians(30)), math.sin(math.radians(30)))
    samples = client.convert(points, triangles, field=quadify.Samples(sample_points, np.tile(direction, (40, 1))))
    uniform = client.convert(points, triangles, field=quadify.Uniform(30))
    assert samples.metrics["mean_e_d"] == pytest.approx(uniform.metrics["mean_e_d"], abs=1e-9)
    assert len(samples.quads) == len(uniform.quads)
    other = client.convert(points, triangles, field=quadify.Uniform(10))
    assert other.metrics["mean_e_d"] != pytest.approx(uniform.metrics["mean_e_d"], abs=1e-6)


def test_grid_directions_are_indexed_row_by_row(client):
    # The mesh lies in the grid's first column of cells (x < 5), whose points all say 0°; the last column says
    # 45°. Read as rows (nx and ny swapped), some 45° would reach the mesh.
    points, triangles = grid_mesh(4, 4, jitter=0.2)
    directions = np.zeros((2, 3, 2))
    directions[:, :, 0] = 1
    directions[:, 2] = (math.sqrt(0.5), math.sqrt(0.5))
    on_grid = client.convert(points, triangles, field=quadify.Grid((0, 0), (5, 5), directions), weight=1.0)
    uniform = client.convert(points, triangles, field=quadify.Uniform(0), weight=1.0)
    np.testing.assert_array_equal(on_grid.quads, uniform.quads)
    assert on_grid.metrics["mean_e_d"] == uniform.metrics["mean_e_d"]


def test_the_boundary_methods_differ(client, data_dir):
    import meshio
    mesh = meshio.read(data_dir / "annulus.msh")
    points, triangles = mesh.points[:, :2], mesh.cells_dict["triangle"]
    idw = client.convert(points, triangles, field=quadify.Boundary("idw")).metrics
    laplace = client.convert(points, triangles, field=quadify.Boundary("laplace")).metrics
    assert idw["mean_e_d"] != laplace["mean_e_d"]
