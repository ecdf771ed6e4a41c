"""convert_many: concurrent conversions over one channel that keep going past failures."""

import threading

import grpc
import numpy as np

import quadify
from conftest import grid_mesh


def test_results_in_input_order_and_failures_kept(client):
    inputs = [grid_mesh(n, n + 1, jitter=0.2, seed=n) for n in range(2, 8)]
    points, triangles = grid_mesh(3, 3)
    triangles[2, 2] = triangles[2, 1]  # a repeated vertex
    inputs.insert(3, {"points": points, "triangles": triangles})
    calls = []
    lock = threading.Lock()

    def progress(done, total, item):
        with lock:
            calls.append((done, total, item.index))

    items = client.convert_many(inputs, jobs=3, progress=progress, pairing="repair")
    assert [item.index for item in items] == list(range(7))
    assert [item.ok for item in items] == [True, True, True, False, True, True, True]
    error = items[3].error
    assert isinstance(error, quadify.ConversionError) and error.code == grpc.StatusCode.INVALID_ARGUMENT
    assert [(f.kind, f.index) for f in error.faults] == [("REPEATED_VERTEX", 2)]
    for item, given in zip(items, inputs):
        if item.ok:  # the same as one call on its own, with the same options
            alone = client.convert(*given, pairing="repair")
            np.testing.assert_array_equal(item.result.quads, alone.quads)
            np.testing.assert_array_equal(item.result.triangles, alone.triangles)
    assert sorted(done for done, _, _ in calls) == list(range(1, 8)) and {t for _, t, _ in calls} == {7}
    assert sorted(index for _, _, index in calls) == list(range(7))


def test_per_input_options_override_the_shared_ones(client):
    mesh = grid_mesh(4, 4, jitter=0.2)
    items = client.convert_many([mesh, {"points": mesh[0], "triangles": mesh[1], "all_quad": True}], jobs=2)
    assert len(items[0].result.triangles) >= 0 and len(items[1].result.triangles) == 0
    assert len(items[1].result.quads) == 4 * len(items[0].result.quads) + 3 * len(items[0].result.triangles)


def test_client_side_errors_are_kept_per_item(client):
    items = client.convert_many([grid_mesh(2, 2), (np.zeros((3, 5)), [[0, 1, 2]])], jobs=2)
    assert items[0].ok and isinstance(items[1].error, ValueError)
