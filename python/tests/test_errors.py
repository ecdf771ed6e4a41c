"""Every failure of a call is one quadify.ConversionError with the gRPC code and the server's faults;
arrays of the wrong shape are a ValueError before anything is sent."""

import socket

import grpc
import numpy as np
import pytest

import quadify
from conftest import grid_mesh, polygon_areas


def _collapse(points, triangles, which):
    """Moves the third corner of each triangle in `which` onto the midpoint of its first two (zero area), each
    a fresh vertex so that no other triangle changes."""
    points, triangles = points.copy(), triangles.copy()
    for t in which:
        a, b, _ = triangles[t]
        triangles[t, 2] = len(points)
        points = np.vstack([points, (points[a] + points[b]) / 2])
    return points, triangles


@pytest.mark.parametrize("all_faults", [True, False])
def test_zero_area_triangles_raise_invalid_argument_naming_them(client, all_faults):
    points, triangles = _collapse(*grid_mesh(5, 5), [3, 17, 40])
    degenerate = np.flatnonzero(polygon_areas(points, triangles) == 0)  # found independently
    assert degenerate.tolist() == [3, 17, 40]
    with pytest.raises(quadify.ConversionError) as caught:
        client.convert(points, triangles, all_faults=all_faults)
    error = caught.value
    assert error.code == grpc.StatusCode.INVALID_ARGUMENT
    zero_area = sorted(f.index for f in error.faults if f.kind == "ZERO_AREA")
    assert zero_area == degenerate.tolist()
    assert error.total_faults == len(error.faults)
    assert "ZERO_AREA" in str(error) and "triangle 3" in error.message


def test_the_full_fault_list_comes_in_the_response(client):
    points, triangles = _collapse(*grid_mesh(15, 10), range(0, 300, 2))  # 150 degenerate triangles
    with pytest.raises(quadify.ConversionError) as caught:
        client.convert(points, triangles)  # all_faults: the report in the response, every fault
    error = caught.value
    assert error.code == grpc.StatusCode.INVALID_ARGUMENT
    assert [(f.kind, f.index) for f in error.faults] == [("ZERO_AREA", t) for t in range(0, 300, 2)]
    assert error.total_faults == 150
    assert error.message.startswith("150 faults in the request\nZERO_AREA 0: triangle 0")


def test_the_trailers_carry_the_first_faults_and_the_total(client):
    points, triangles = _collapse(*grid_mesh(15, 10), range(0, 300, 2))
    with pytest.raises(quadify.ConversionError) as caught:
        client.convert(points, triangles, all_faults=False)
    error = caught.value
    assert error.code == grpc.StatusCode.INVALID_ARGUMENT
    # the first faults, in the order found, as many as fit the server's trailer budget
    assert 0 < len(error.faults) < 100
    assert [(f.kind, f.index) for f in error.faults] == [("ZERO_AREA", 2 * i) for i in range(len(error.faults))]
    assert error.total_faults == 150 and "150 faults in the request" in error.message


def test_index_out_of_range_names_the_triangle(client):
    points, triangles = grid_mesh(3, 3)
    triangles[5, 1] = len(points) + 10
    with pytest.raises(quadify.ConversionError) as caught:
        client.convert(points, triangles)
    assert caught.value.code == grpc.StatusCode.INVALID_ARGUMENT
    assert [(f.kind, f.index) for f in caught.value.faults] == [("INDEX_OUT_OF_RANGE", 5)]


def test_bad_options_are_server_faults(client):
    points, triangles = grid_mesh(3, 3)
    with pytest.raises(quadify.ConversionError) as caught:
        client.convert(points, triangles, weight=1.5)
    assert [f.kind for f in caught.value.faults] == ["BAD_WEIGHT"]
    with pytest.raises(quadify.ConversionError) as caught:
        zero = np.zeros((2, 2, 2))
        zero[1, 1] = (1, 0)
        client.convert(points, triangles, field=quadify.Grid(origin=(0, 0), spacing=(3, 3), directions=zero))
    assert {(f.kind, f.index) for f in caught.value.faults} == {("ZERO_FIELD_VECTOR", i) for i in (0, 1, 2)}


def test_unreachable_server_is_unavailable():
    with socket.socket() as s:  # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with quadify.Client(f"127.0.0.1:{port}", timeout=10) as client:
        with pytest.raises(quadify.ConversionError) as caught:
            client.convert(*grid_mesh(2, 2))
    assert caught.value.code == grpc.StatusCode.UNAVAILABLE


def test_deadline_is_deadline_exceeded(client):
    with pytest.raises(quadify.ConversionError) as caught:
        client.convert(*grid_mesh(200, 200), timeout=1e-6)
    assert caught.value.code == grpc.StatusCode.DEADLINE_EXCEEDED


@pytest.mark.parametrize("points,triangles,message", [
    (np.zeros((4, 4)), [[0, 1, 2]], "points must be"),
    (np.zeros((4, 2)), [[0, 1]], "triangles must be"),
    (np.zeros((4, 2)), [[0, 1, -2]], "triangles 0: vertex index"),
    (np.zeros((4, 2)), [[0.0, 1.0, 2.0]], "must hold integers"),
])
def test_malformed_arrays_are_value_errors(client, points, triangles, message):
    with pytest.raises(ValueError, match=message):
        client.convert(points, triangles)


def test_unknown_option_names_list_the_choices(client):
    with pytest.raises(ValueError, match="'greedy', 'repair', 'optimal'"):
        client.convert(*grid_mesh(2, 2), pairing="best")
    with pytest.raises(ValueError, match="boundary method"):
        client.convert(*grid_mesh(2, 2), field=quadify.Boundary("harmonic"))


def test_a_request_over_the_message_limit_is_refused_before_sending_naming_its_size(server, client, monkeypatch):
    points, triangles = grid_mesh(3, 3)
    import quadify.client as module
    monkeypatch.setattr(module, "_MAX_MESSAGE_BYTES", 100)  # the 2 GiB limit, scaled down to this small mesh
    before = server.settled_finished_requests()
    with pytest.raises(ValueError, match=r"the request for 18 triangles would be .* GiB.*under 2 GiB"):
        client.convert(points, triangles)
    assert server.settled_finished_requests() == before  # refused before it was sent
    monkeypatch.setattr(module, "_MAX_MESSAGE_BYTES", 2**31 - 1)
    assert len(client.convert(points, triangles).quads) == 9
