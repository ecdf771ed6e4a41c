"""Client.convert against a real server: invariants of the result, checked with numpy."""

import meshio
import numpy as np
import pytest

import quadify
from conftest import grid_mesh, polygon_areas


@pytest.fixture(scope="module")
def plate(data_dir):
    mesh = meshio.read(data_dir / "plate_hole.msh")
    return mesh.points[:, :2], mesh.cells_dict["triangle"]


@pytest.mark.parametrize("options", [
    {},
    {"pairing": "repair", "field": quadify.Uniform(30)},
    {"all_quad": True},
    {"smoothing_iterations": 5, "field": quadify.Boundary("laplace")},
])
def test_elements_cover_the_input_area(client, plate, options):
    points, triangles = plate
    result = client.convert(points, triangles, **options)
    input_area = np.abs(polygon_areas(points, triangles)).sum()
    quad_areas, triangle_areas = polygon_areas(result.vertices, result.quads), \
        polygon_areas(result.vertices, result.triangles)
    # counter-clockwise, and the signed areas add up to the domain's (smoothing moves only interior nodes)
    assert (quad_areas > 0).all() and (triangle_areas > 0).all()
    assert quad_areas.sum() + triangle_areas.sum() == pytest.approx(input_area, rel=1e-12)
    assert result.metrics["quads"] == len(result.quads) and result.metrics["triangles"] == len(result.triangles)
    assert result.metrics["vertices"] == len(result.vertices)


def test_element_sources_partition_the_input_triangles(client, plate):
    points, triangles = plate
    result = client.convert(points, triangles, pairing="repair")
    sources = np.concatenate([result.quad_sources.ravel(), result.triangle_sources])
    np.testing.assert_array_equal(np.sort(sources), np.arange(len(triangles)))
    # a quad's corners are the corners of its two source triangles, and a leftover triangle is its source
    for quad, (a, b) in zip(result.quads, result.quad_sources):
        assert set(quad.tolist()) == set(triangles[a].tolist()) | set(triangles[b].tolist())
    for triangle, source in zip(result.triangles, result.triangle_sources):
        assert set(triangle.tolist()) == set(triangles[source].tolist())
    np.testing.assert_array_equal(result.vertices, points)  # no split, no smoothing: the input's vertices


def test_all_quad_leaves_no_triangle_and_splits_each_source(client, plate):
    points, triangles = plate
    paired = client.convert(points, triangles)
    split = client.convert(points, triangles, all_quad=True)
    assert len(split.triangles) == 0
    # Figure 2: each quad becomes four quads, each leftover triangle three
    assert len(split.quads) == 4 * len(paired.quads) + 3 * len(paired.triangles)
    singles = split.quad_sources[:, 1] == -1
    np.testing.assert_array_equal(np.sort(split.quad_sources[singles, 0]),
                                  np.sort(np.repeat(paired.triangle_sources, 3)))


def test_a_structured_grid_pairs_into_its_squares(client):
    points, triangles = grid_mesh(12, 8)
    result = client.convert(points, triangles, field=quadify.Uniform(0), weight=1.0)
    assert len(result.quads) == 12 * 8 and len(result.triangles) == 0
    np.testing.assert_allclose(polygon_areas(result.vertices, result.quads), 1.0)
    assert result.metrics["mean_e_d"] == pytest.approx(0, abs=1e-9)  # every edge along x or y
    assert result.metrics["mean_e_g"] == pytest.approx(0, abs=1e-9)  # squares
    assert list(result.timings_ms)[0] == "validate" and result.total_ms > 0 and result.request_id


def test_three_dimensional_points_keep_their_plane(client):
    points, triangles = grid_mesh(4, 3)
    points3 = np.column_stack([points, np.full(len(points), 2.5)])
    result = client.convert(points3, triangles)
    assert result.vertices.shape == (len(points), 3)
    np.testing.assert_array_equal(result.vertices[:, 2], 2.5)


def test_regions_and_tagged_edges_come_back(client):
    points, triangles = grid_mesh(6, 4)
    centroids_x = points[triangles][:, :, 0].mean(axis=1)
    regions = np.where(centroids_x < 3, 1, 2)
    # the vertical line x = 3, from (3, 0) to (3, 4), tagged 7
    edges = np.array([[3 + 7 * j, 3 + 7 * (j + 1)] for j in range(4)])
    result = client.convert(points, triangles, regions=regions, tagged_edges=edges,
                            tagged_edge_tags=np.full(4, 7))
    np.testing.assert_array_equal(result.quad_regions, regions[result.quad_sources[:, 0]])
    np.testing.assert_array_equal(result.quad_regions, regions[result.quad_sources[:, 1]])  # never mixed
    np.testing.assert_array_equal(result.triangle_regions, regions[result.triangle_sources])
    assert {tuple(sorted(e)) for e in result.tagged_edges.tolist()} == {tuple(sorted(e)) for e in edges.tolist()}
    np.testing.assert_array_equal(result.tagged_edge_tags, 7)
    assert client.convert(points, triangles).quad_regions is None


def test_weight_trades_shape_for_direction(client, plate):
    points, triangles = plate
    shape = client.convert(points, triangles, field=quadify.Uniform(30), weight=0.0).metrics
    direction = client.convert(points, triangles, field=quadify.Uniform(30), weight=1.0).metrics
    assert direction["mean_e_d"] < shape["mean_e_d"]
    assert shape["mean_e_g"] < direction["mean_e_g"]


def test_health_is_serving(client):
    assert client.health() == "SERVING"
    assert client.health("quadify.v1.MeshConverter") == "SERVING"
    with pytest.raises(quadify.ConversionError) as caught:
        client.health("no.such.Service")
    assert caught.value.code.name == "NOT_FOUND"
