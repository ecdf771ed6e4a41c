"""The numpy wire codec against protobuf's own encoder and parser (the independent reference)."""

import numpy as np
import pytest

from quadify import _wire
from quadify._proto import quadify_pb2 as pb
from quadify.client import _encode_request

# Every varint length boundary of 32 and 64 bits, and negatives (10-byte varints).
_EDGES_U32 = [0, 1, 127, 128, 16383, 16384, 2**21 - 1, 2**21, 2**28 - 1, 2**28, 2**32 - 1]
_EDGES_I32 = [0, 1, -1, 127, 128, -128, 2**31 - 1, -(2**31), 300000, -300000]
_RESPONSE_FIELDS = pb.ConvertResponse.DESCRIPTOR.fields_by_name


def _random_u32(rng, n):
    # mixed lengths: values drawn with 1 to 32 significant bits
    return (rng.integers(0, 2**32, n, dtype=np.uint64) >> rng.integers(0, 32, n).astype(np.uint64)).astype(np.uint32)


def test_varints_encode_as_protobuf_does():
    rng = np.random.default_rng(7)
    triangles = np.concatenate([_EDGES_U32, _random_u32(rng, 5000)]).astype(np.uint32)
    regions = np.concatenate([_EDGES_I32, rng.integers(-(2**31), 2**31, 5000)]).astype(np.int32)
    reference = pb.Mesh()
    reference.triangles.extend(triangles.tolist())
    reference.regions.extend(regions.tolist())
    ours = (_wire.packed_record(pb.Mesh.DESCRIPTOR.fields_by_name["triangles"], triangles) +
            _wire.packed_record(pb.Mesh.DESCRIPTOR.fields_by_name["regions"], regions))
    assert ours == reference.SerializeToString()


def test_uniform_length_varints_take_the_fast_path_and_still_match():
    values = np.full(100, 300, dtype=np.uint32)  # every value two bytes long
    reference = pb.Mesh()
    reference.triangles.extend(values.tolist())
    assert _wire.packed_record(pb.Mesh.DESCRIPTOR.fields_by_name["triangles"], values) == \
        reference.SerializeToString()


def test_varints_decode_what_protobuf_encodes():
    rng = np.random.default_rng(8)
    quads = np.concatenate([_EDGES_U32, _random_u32(rng, 4000)]).astype(np.uint32)
    sources = np.concatenate([_EDGES_I32, rng.integers(-(2**31), 2**31, 4000)]).astype(np.int32)
    response = pb.ConvertResponse(dimension=2, request_id="r7", total_ms=3.5, warnings=["w1", "w2"])
    response.quads.extend(quads.tolist())
    response.quad_sources.extend(sources.tolist())
    response.coordinates.extend(rng.normal(size=3000).tolist())
    response.metrics.quads = 11
    response.stage_timings.add(stage="validate", ms=1.25)
    message, arrays = _wire.parse_with_arrays(pb.ConvertResponse, response.SerializeToString())
    np.testing.assert_array_equal(arrays["quads"], quads)
    np.testing.assert_array_equal(arrays["quad_sources"], sources)
    np.testing.assert_array_equal(arrays["coordinates"], np.array(response.coordinates))
    assert arrays["quads"].dtype == np.uint32 and arrays["quad_sources"].dtype == np.int32
    assert arrays["triangles"].shape == (0,)
    assert (message.request_id, message.total_ms, list(message.warnings)) == ("r7", 3.5, ["w1", "w2"])
    assert message.metrics.quads == 11 and message.stage_timings[0].stage == "validate"
    assert len(message.quads) == 0  # the arrays are not decoded twice


def test_64_bit_varints_round_trip():
    values = np.array([0, 1, 2**35, 2**56 + 3, 2**63 - 1, -1, -(2**63)], dtype=np.int64)
    np.testing.assert_array_equal(_wire.decode_varints(_wire.encode_varints(values), np.int64), values)


def test_unpacked_repeated_fields_are_accepted():
    # A parser must accept a repeated scalar sent one record per value (wire type 0), though ours never does.
    number = _RESPONSE_FIELDS["quads"].number
    data = b"".join(_wire.encode_varint(number << 3) + _wire.encode_varint(v) for v in (5, 300, 7))
    data += pb.ConvertResponse(request_id="x").SerializeToString()
    message, arrays = _wire.parse_with_arrays(pb.ConvertResponse, data)
    np.testing.assert_array_equal(arrays["quads"], [5, 300, 7])
    assert message.request_id == "x"


def test_truncated_bytes_raise_value_error():
    response = pb.ConvertResponse()
    response.quads.extend([1, 2, 300000])
    data = response.SerializeToString()
    with pytest.raises(ValueError):
        _wire.parse_with_arrays(pb.ConvertResponse, data[:-1])
    with pytest.raises(ValueError):
        _wire.decode_varints(b"\x80\x80", np.uint32)


def test_request_bytes_parse_as_the_request_protobuf_would_build():
    points = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    triangles = np.array([[0, 1, 2], [0, 2, 3]])
    field = pb.Field(weight=0.25)
    field.boundary.method = pb.BoundaryField.METHOD_LAPLACE
    options = pb.Options(pairing=pb.PAIRING_REPAIR, smoothing_iterations=3)
    rest = pb.ConvertRequest(field=field, options=options, faults_in_response=True)
    data = _encode_request(points, triangles, np.array([4, -2]), np.array([[0, 1]]), np.array([9]), rest)

    expected = pb.ConvertRequest(field=field, options=options, faults_in_response=True)
    expected.mesh.dimension = 2
    expected.mesh.coordinates.extend(points.ravel().tolist())
    expected.mesh.triangles.extend(triangles.ravel().tolist())
    expected.mesh.regions.extend([4, -2])
    expected.mesh.tagged_edges.extend([0, 1])
    expected.mesh.tagged_edge_tags.extend([9])
    assert pb.ConvertRequest.FromString(data) == expected
