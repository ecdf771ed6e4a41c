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


@pytest.mark.parametrize("method", ["flip", "remesh"])
def test_the_sources_index_the_returned_triangulation(client, plate, method):
    points, triangles = plate
    result = client.convert(points, triangles, field=quadify.Uniform(30), retriangulate=method)
    paired = result.retriangulated
    assert paired is not None
    if method == "flip":
        np.testing.assert_array_equal(paired.vertices, points)  # every vertex where it was
        assert len(paired.triangles) == len(triangles) and paired.edges_flipped > 0
    else:
        assert paired.vertices_added > 0
    np.testing.assert_array_equal(result.vertices, paired.vertices)  # no split, no smoothing
    sources = np.concatenate([result.quad_sources.ravel(), result.triangle_sources])
    np.testing.assert_array_equal(np.sort(sources), np.arange(len(paired.triangles)))
    for quad, (a, b) in zip(result.quads, result.quad_sources):
        assert set(quad.tolist()) == set(paired.triangles[a].tolist()) | set(paired.triangles[b].tolist())
    areas = polygon_areas(paired.vertices, paired.triangles)
    assert (areas > 0).all()
    assert areas.sum() == pytest.approx(np.abs(polygon_areas(points, triangles)).sum(), rel=1e-12)
    assert _boundary_edges(paired.vertices, paired.triangles) == _boundary_edges(points, triangles)


def test_without_retriangulation_none_comes_back(client, plate):
    points, triangles = plate
    assert client.convert(points, triangles).retriangulated is None


def test_an_unknown_retriangulation_is_a_value_error_before_sending(client, plate):
    points, triangles = plate
    with pytest.raises(ValueError, match="retriangulate must be one of"):
        client.convert(points, triangles, retriangulate="delaunay")
