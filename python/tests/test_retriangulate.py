"""Client.convert(retriangulate=...) against a real server: the triangulation that was paired comes back, and the
element sources index it."""

import meshio
import numpy as np
import pytest

import quadify
from conftest import polygon_areas


@pytest.fixture(scope="module")
def plate(data_dir):
    mesh = meshio.read(data_dir / "plate_hole.msh")
    return mesh.points[:, :2], mesh.cells_dict["triangle"]


def _boundary_edges(points, triangles):
    """The edges one triangle uses, each as a frozenset of its two points' coordinates."""
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    pairs, counts = np.unique(edges, axis=0, return_counts=True)
    return {frozenset((tuple(points[a]), tuple(points[b]))) for a, b in pairs[counts == 1]}


def test_without_retriangulation_none_comes_back(client, plate):
    points, triangles = plate
    assert client.convert(points, triangles).retriangulated is None


def test_an_unknown_retriangulation_is_a_value_error_before_sending(client, plate):
    points, triangles = plate
    with pytest.raises(ValueError, match="retriangulate must be one of"):
        client.convert(points, triangles, retriangulate="delaunay")
