"""quadify.Client: a channel to one or more quadify servers, and the Convert call on numpy arrays."""

import json
import os
import random
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field as dataclass_field
from typing import Any, Dict, List, Optional

import grpc
import numpy as np

from . import _wire
from ._proto import quadify_pb2 as pb
from .errors import ConversionError, from_fault_report, from_rpc_error
from .fields import field_proto

DEFAULT_TARGET = "127.0.0.1:50051"
# Convert is idempotent: a call that found its server gone is tried again, on another replica when there is one.
MAX_ATTEMPTS = 4

_SERVICE = pb.DESCRIPTOR.services_by_name["MeshConverter"]
_CONVERT_METHOD = f"/{_SERVICE.full_name}/{_SERVICE.methods_by_name['Convert'].name}"
_HEALTH_SERVICE = "grpc.health.v1.Health"
_HEALTH_METHOD = f"/{_HEALTH_SERVICE}/Check"
_HEALTH_STATUSES = ("UNKNOWN", "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN")
# A retried call resends its request, so gRPC keeps a copy: up to 256 KiB by default, after which the call is no
# longer retried. Requests of a million triangles are about 20 MB.
_RETRY_BUFFER_BYTES = 1 << 30
# Servers before faults_in_response put up to 100 faults in an INVALID_ARGUMENT's trailers twice (the message, and
# the base64 FaultReport of grpc-status-details-bin): about 10 KB, over gRPC's default limit of 8 KiB, which turns
# the error into RESOURCE_EXHAUSTED "received initial metadata size exceeds limit".
_MAX_METADATA_BYTES = 1 << 20


def _enum_table(enum, prefix):
    """{"greedy": PAIRING_GREEDY, …} from a proto enum, without its UNSPECIFIED value, and None for that."""
    table = {name.removeprefix(prefix).lower(): value for name, value in enum.items()
             if not name.endswith("_UNSPECIFIED")}
    table[None] = 0
    return table


_PAIRINGS = _enum_table(pb.PairingStrategy, "PAIRING_")
_SMOOTHINGS = _enum_table(pb.SmoothingMethod, "SMOOTHING_")
_AVERAGINGS = _enum_table(pb.Averaging, "AVERAGING_")
_RETRIANGULATIONS = _enum_table(pb.Retriangulation, "RETRIANGULATION_")


def default_target():
    """$QUADIFY_SERVER, else 127.0.0.1:50051 (as the CLI)."""
    return os.environ.get("QUADIFY_SERVER") or DEFAULT_TARGET


def service_config():
    """The channel's service config (the CLI's too, client/target.cpp): round_robin over every address the target
    resolves to, and Convert and Check retried on UNAVAILABLE (at most MAX_ATTEMPTS tries, exponential backoff
    from 0.2 s up to 2 s)."""
    return json.dumps({
        "loadBalancingConfig": [{"round_robin": {}}],
        "methodConfig": [{
            "name": [{"service": _SERVICE.full_name}, {"service": _HEALTH_SERVICE}],
            "retryPolicy": {
                "maxAttempts": MAX_ATTEMPTS,
                "initialBackoff": "0.2s",
                "maxBackoff": "2s",
                "backoffMultiplier": 2,
                "retryableStatusCodes": ["UNAVAILABLE"],
            },
        }],
    })


def shuffled_target(target, rng=random):
    """`target` with the addresses of an ipv4:/ipv6: list in random order, so that fresh clients (one per
    process in a script) do not all start at the first replica; other targets unchanged."""
    scheme, colon, addresses = target.partition(":")
    if colon and scheme in ("ipv4", "ipv6") and "," in addresses:
        parts = addresses.split(",")
        rng.shuffle(parts)
        return f"{scheme}:{','.join(parts)}"
    return target


@dataclass
class ConvertResult:
    """A converted mesh as numpy arrays, with the server's figures.

    quads are counter-clockwise (Q, 4) vertex indices, triangles the (T, 3) leftovers; quad_sources (Q, 2) and
    triangle_sources (T,) name the input triangles each element was made of (the second of a quad's is -1 for a
    quad split from one triangle); the regions are None unless the request had regions."""

    vertices: np.ndarray
    quads: np.ndarray
    triangles: np.ndarray
    quad_sources: np.ndarray
    triangle_sources: np.ndarray
    quad_regions: Optional[np.ndarray]
    triangle_regions: Optional[np.ndarray]
    tagged_edges: np.ndarray
    tagged_edge_tags: np.ndarray
    metrics: Dict[str, Any]  # the proto's Metrics fields: quads, triangles, mean_e_g, mean_e_d, e_t, …
    timings_ms: Dict[str, float]  # the core's stages, in pipeline order
    total_ms: float  # the core's whole conversion
    warnings: List[str]
    request_id: str
    client_ms: Dict[str, float] = dataclass_field(default_factory=dict)  # request, rpc, response
    # With retriangulate: the triangulation that was converted (the element sources index its triangles).
    retriangulated: Optional["Retriangulated"] = None


@dataclass
class Retriangulated:
    """The triangulation a retriangulate="flip" or "remesh" conversion paired: vertices (V, 2) or (V, 3) (the first
    of the result's vertices, before smoothing moved any), counter-clockwise triangles (T, 3), regions (T,) or
    None, and how many edges were flipped and interior vertices placed."""

    vertices: np.ndarray
    triangles: np.ndarray
    regions: Optional[np.ndarray]
    edges_flipped: int
    vertices_added: int


@dataclass
class BatchItem:
    """One input of Client.convert_many: its position, and either its result or the exception it raised."""

    index: int
    result: Optional[ConvertResult] = None
    error: Optional[Exception] = None

    @property
    def ok(self):
        return self.error is None


class Client:
    """A channel to quadify servers.

    `target` is a gRPC target: host:port, dns:///host:port (every address the name resolves to) or
    ipv4:a:p,b:p,… (a fixed list); default $QUADIFY_SERVER, else 127.0.0.1:50051. Calls are spread over the
    addresses round robin and retried on UNAVAILABLE (service_config()).

    TLS: `tls_ca` (the CA to trust; default the system's) and, for client certificates, `tls_cert` and
    `tls_key`, each a PEM file path or PEM bytes (default, as for the CLI: $QUADIFY_TLS_CA, $QUADIFY_TLS_CERT,
    $QUADIFY_TLS_KEY); TLS is on when any of them is set or `tls` is True. `tls_server_name` checks the server's
    certificate against this name instead of the target's host. `token` (or the first line of `token_file`;
    default $QUADIFY_TOKEN) is sent as `authorization: Bearer TOKEN` with every call (in clear text without TLS).
    `timeout`: the default deadline of each call, in seconds (None: none). `channel_options` are added to the
    channel's; `rng` shuffles ipv4:/ipv6: lists (a seeded random.Random makes the order repeatable)."""

    def __init__(self, target=None, *, tls_ca=None, tls_cert=None, tls_key=None, tls=None, tls_server_name=None,
                 token=None, token_file=None, timeout=None, channel_options=(), rng=random):
        self.target = target or default_target()
        self.timeout = timeout
        tls_ca, tls_cert, tls_key = (value if value is not None else os.environ.get(variable) or None for
                                     value, variable in ((tls_ca, "QUADIFY_TLS_CA"), (tls_cert, "QUADIFY_TLS_CERT"),
                                                         (tls_key, "QUADIFY_TLS_KEY")))
        if token is None:
            token = _first_line(token_file) if token_file is not None else os.environ.get("QUADIFY_TOKEN", "").strip()
        self._metadata = (("authorization", f"Bearer {token}"),) if token else None
        options = [
            ("grpc.max_receive_message_length", -1),
            ("grpc.max_send_message_length", -1),
            ("grpc.service_config", service_config()),
            ("grpc.service_config_disable_resolution", 1),  # ours alone, not one from DNS TXT records
            ("grpc.enable_retries", 1),
            ("grpc.per_rpc_retry_buffer_size", _RETRY_BUFFER_BYTES),
            ("grpc.max_metadata_size", _MAX_METADATA_BYTES),
        ]
        if tls_server_name:
            options.append(("grpc.ssl_target_name_override", tls_server_name))
        options.extend(channel_options)
        channel_target = shuffled_target(self.target, rng)
        if tls or tls_ca is not None or tls_cert is not None or tls_key is not None:
            if (tls_cert is None) != (tls_key is None):
                raise ValueError("tls_cert and tls_key go together (a client certificate and its key)")
            credentials = grpc.ssl_channel_credentials(
                root_certificates=_pem(tls_ca), private_key=_pem(tls_key), certificate_chain=_pem(tls_cert))
            self._channel = grpc.secure_channel(channel_target, credentials, options)
        else:
            self._channel = grpc.insecure_channel(channel_target, options)
        # Bytes in, bytes out: the request and response are encoded here with numpy (_wire), not by protobuf.
        self._convert = self._channel.unary_unary(_CONVERT_METHOD)
        self._health = self._channel.unary_unary(_HEALTH_METHOD)

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def wait_ready(self, timeout=5.0):
        """Blocks until the channel is connected; ConversionError UNAVAILABLE after `timeout` seconds."""
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout)
        except grpc.FutureTimeoutError:
            raise ConversionError(grpc.StatusCode.UNAVAILABLE,
                                  f"no connection to {self.target} within {timeout} s") from None

    def health(self, service="", timeout=5.0):
        """The server's grpc.health.v1 status for `service` ("" is the whole server): "SERVING", …"""
        request = _wire.message_record(1, service.encode()) if service else b""
        try:
            response = self._health(request, timeout=timeout, metadata=self._metadata)
        except grpc.RpcError as error:
            raise from_rpc_error(error) from None
        status, pos = 0, 0
        while pos < len(response):  # HealthCheckResponse: status = 1 (an enum); skip anything else
            key, pos = _wire.read_varint(response, pos)
            if key == (1 << 3):
                status, pos = _wire.read_varint(response, pos)
            else:
                pos = _wire.skip_field(response, pos, key & 7)
        return _HEALTH_STATUSES[status] if status < len(_HEALTH_STATUSES) else str(status)

    def convert(self, points, triangles, *, field=None, weight=None, averaging=None, max_grid_points_per_axis=0,
                pairing=None, repair_max_path_cost=0.0, all_quad=False, smoothing_iterations=0, smoothing=None,
                regions=None, tagged_edges=None, tagged_edge_tags=None, retriangulate=None, all_faults=True,
                timeout=...):
        """Converts one triangle mesh: `points` (V, 2), or (V, 3) with one z for all; `triangles` (T, 3) vertex
        indices, either orientation. Returns a ConvertResult; raises ConversionError when the server says no,
        and ValueError for arrays of the wrong shape (before anything is sent).

        field: a quadify.Boundary (default), Uniform, Samples or Grid, a dict, or a spec string ("uniform:30");
        weight: a of eq. 8 in [0, 1] (None: 0.5); averaging "cross" (default) or "paper";
        pairing "repair" (default), "greedy" (the paper) or "optimal"; repair_max_path_cost (repair only; 0: 2.0,
        math.inf: no bound); all_quad; smoothing_iterations and smoothing "guarded" (default) or "laplacian";
        regions: one id per triangle; tagged_edges (E, 2) mesh edges kept in the output, with tagged_edge_tags
        (E,); retriangulate "none" (default), "flip" (interior edges flipped toward field-aligned quads, every vertex
        kept) or "remesh" (new interior vertices along the field; planar meshes), the converted triangulation in
        ConvertResult.retriangulated; timeout in seconds (default: the client's). all_faults: the server answers an invalid request with its
        full fault report in the response (faults_in_response; every fault) rather than with the first faults
        that fit in the status trailers; either way it is a ConversionError INVALID_ARGUMENT."""
        started = time.perf_counter()
        points = np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] not in (2, 3):
            raise ValueError(f"points must be a (V, 2) or (V, 3) array, got shape {points.shape}")
        request = _encode_request(
            points, triangles, regions, tagged_edges, tagged_edge_tags,
            pb.ConvertRequest(
                field=_field_message(field, points, weight, averaging, max_grid_points_per_axis),
                options=pb.Options(
                    pairing=_choice("pairing", pairing, _PAIRINGS),
                    all_quad=bool(all_quad),
                    smoothing_iterations=int(smoothing_iterations),
                    smoothing=_choice("smoothing", smoothing, _SMOOTHINGS),
                    repair_max_path_cost=float(repair_max_path_cost),
                    retriangulate=_choice("retriangulate", retriangulate, _RETRIANGULATIONS)),
                faults_in_response=bool(all_faults)))
        if len(request) > _MAX_MESSAGE_BYTES:
            raise ValueError(f"the request for {len(triangles)} triangles would be {len(request) / 2**30:.2f} GiB, and "
                             "a gRPC message must stay under 2 GiB (about 100 million triangles): split the mesh and "
                             "convert the parts")
        encoded = time.perf_counter()
        try:
            response = self._convert(request, timeout=self.timeout if timeout is ... else timeout,
                                     metadata=self._metadata)
        except grpc.RpcError as error:
            raise from_rpc_error(error) from None
        answered = time.perf_counter()
        result = _decode_response(response, with_regions=regions is not None)
        result.client_ms = {"request": 1000 * (encoded - started), "rpc": 1000 * (answered - encoded),
                            "response": 1000 * (time.perf_counter() - answered)}
        return result

    def convert_many(self, inputs, *, jobs=4, progress=None, **options):
        """Converts many meshes, `jobs` at a time over this client's channel, and keeps going past failures.

        Each input is (points, triangles) or a dict of convert()'s arguments (its entries override `options`,
        which apply to every input). Returns one BatchItem per input, in input order, holding the result or the
        exception. progress(done, total, item), if given, is called as each conversion finishes."""
        inputs = list(inputs)
        items = [BatchItem(index) for index in range(len(inputs))]

        def run(index):
            arguments = dict(options)
            given = inputs[index]
            arguments.update(given if isinstance(given, dict) else {"points": given[0], "triangles": given[1]})
            try:
                items[index].result = self.convert(arguments.pop("points"), arguments.pop("triangles"), **arguments)
            except Exception as error:  # noqa: BLE001 - one bad input must not stop the batch; it is reported
                items[index].error = error
            return items[index]

        with ThreadPoolExecutor(max_workers=max(1, int(jobs))) as pool:
            futures = [pool.submit(run, index) for index in range(len(inputs))]
            for done, future in enumerate(as_completed(futures), start=1):
                if progress is not None:
                    progress(done, len(inputs), future.result())
        return items


# ---------------------------------------------------------------------------------------------------------------
# Request and response


def _field_message(field, points, weight, averaging, max_grid_points_per_axis):
    message = field_proto(field, points)
    message.averaging = _choice("averaging", averaging, _AVERAGINGS)
    message.max_grid_points_per_axis = int(max_grid_points_per_axis)
    if weight is not None:
        message.weight = float(weight)
    return message


_MESH_FIELDS = pb.Mesh.DESCRIPTOR.fields_by_name


_MAX_MESSAGE_BYTES = 2**31 - 1  # protobuf's and gRPC's limit on one message, as the C++ client's check_request_size


def _encode_request(points, triangles, regions, tagged_edges, tagged_edge_tags, rest):
    """The bytes of a ConvertRequest: the mesh's packed arrays encoded by _wire, and `rest` (a ConvertRequest
    without its mesh: field, options, …) by protobuf (a message is the concatenation of its fields' records)."""
    triangles = _index_array("triangles", triangles, 3)
    chunks = [pb.Mesh(dimension=points.shape[1]).SerializeToString(),
              *_wire.packed_chunks(_MESH_FIELDS["coordinates"], points),
              *_wire.packed_chunks(_MESH_FIELDS["triangles"], triangles)]
    if regions is not None:
        regions = _int32_array("regions", regions)
        if regions.shape != (len(triangles),):
            raise ValueError(f"regions must hold one id per triangle ({len(triangles)}), got shape {regions.shape}")
        chunks += _wire.packed_chunks(_MESH_FIELDS["regions"], regions)
    if tagged_edges is not None:
        edges = _index_array("tagged_edges", tagged_edges, 2)
        chunks += _wire.packed_chunks(_MESH_FIELDS["tagged_edges"], edges)
        if tagged_edge_tags is not None:
            tags = _int32_array("tagged_edge_tags", tagged_edge_tags)
            if tags.shape != (len(edges),):
                raise ValueError(f"tagged_edge_tags must hold one tag per tagged edge ({len(edges)}), "
                                 f"got shape {tags.shape}")
            chunks += _wire.packed_chunks(_MESH_FIELDS["tagged_edge_tags"], tags)
    elif tagged_edge_tags is not None:
        raise ValueError("tagged_edge_tags given without tagged_edges")
    mesh_number = pb.ConvertRequest.DESCRIPTOR.fields_by_name["mesh"].number
    return b"".join([*_wire.message_chunks(mesh_number, chunks), rest.SerializeToString()])  # the arrays' one copy


def _index_array(what, values, width):
    array = np.asarray(values)
    if array.size == 0:
        array = array.reshape(0, width)
    if array.ndim != 2 or array.shape[1] != width:
        raise ValueError(f"{what} must be an (N, {width}) array of vertex indices, got shape {array.shape}")
    if array.dtype.kind not in "iu":
        raise ValueError(f"{what} must hold integers, got {array.dtype}")
    if array.size and (array.min() < 0 or array.max() > np.iinfo(np.uint32).max):
        bad = (array < 0) | (array > np.iinfo(np.uint32).max)
        row = int(np.flatnonzero(bad.any(axis=1))[0])
        raise ValueError(f"{what} {row}: vertex index {array[row].tolist()} is negative or over 2**32 - 1")
    return array


def _int32_array(what, values):
    array = np.asarray(values)
    if array.dtype.kind not in "iu":
        raise ValueError(f"{what} must hold integers, got {array.dtype}")
    info = np.iinfo(np.int32)
    if array.size and (array.min() < info.min or array.max() > info.max):
        raise ValueError(f"{what}: values must fit in 32-bit signed integers")
    return array


def _choice(what, value, table):
    if value not in table:
        names = ", ".join(repr(name) for name in table if name is not None)
        raise ValueError(f"{what} must be one of {names}; got {value!r}")
    return table[value]


def _malformed(why):
    return ConversionError(grpc.StatusCode.INTERNAL, f"the server's response is malformed: {why}")


def _decode_response(data, with_regions):
    try:
        message, arrays = _wire.parse_with_arrays(pb.ConvertResponse, data)
    except Exception as error:  # noqa: BLE001 - DecodeError or ValueError from the bytes
        raise _malformed(str(error)) from None
    if message.HasField("faults"):  # an invalid request, answered in full because it asked for faults_in_response
        raise from_fault_report(message.faults)
    dimension = message.dimension or 2
    coordinates, quads, triangles = arrays["coordinates"], arrays["quads"], arrays["triangles"]
    if dimension not in (2, 3) or len(coordinates) % dimension or len(quads) % 4 or len(triangles) % 3:
        raise _malformed("array lengths do not fit")
    vertex_count, quad_count, triangle_count = len(coordinates) // dimension, len(quads) // 4, len(triangles) // 3
    if len(arrays["quad_sources"]) != 2 * quad_count or len(arrays["triangle_sources"]) != triangle_count:
        raise _malformed("the element sources do not match the elements")
    tagged_edges = arrays["tagged_edges"]
    for name in ("quads", "triangles", "tagged_edges"):
        if len(arrays[name]) and int(arrays[name].max()) >= vertex_count:
            raise _malformed(f"a vertex index of {name} is out of range")
    if len(tagged_edges) % 2 or len(arrays["tagged_edge_tags"]) not in (0, len(tagged_edges) // 2):
        raise _malformed("the tagged edges and their tags do not match")
    tags = arrays["tagged_edge_tags"]
    if len(tags) == 0:
        tags = np.zeros(len(tagged_edges) // 2, dtype=np.int32)
    quad_regions = triangle_regions = None
    if with_regions:
        quad_regions, triangle_regions = arrays["quad_regions"], arrays["triangle_regions"]
        if len(quad_regions) != quad_count or len(triangle_regions) != triangle_count:
            raise _malformed("the regions do not match the elements")
    retriangulated = None
    if message.HasField("retriangulated"):
        mesh = message.retriangulated.mesh
        mesh_dimension = mesh.dimension or 2
        mesh_points = np.asarray(mesh.coordinates, dtype=np.float64)
        mesh_triangles = np.asarray(mesh.triangles, dtype=np.uint32)
        if mesh_dimension not in (2, 3) or len(mesh_points) % mesh_dimension or len(mesh_triangles) % 3:
            raise _malformed("the retriangulated mesh's array lengths do not fit")
        if len(mesh_triangles) and int(mesh_triangles.max()) >= len(mesh_points) // mesh_dimension:
            raise _malformed("a vertex index of the retriangulated triangles is out of range")
        retriangulated = Retriangulated(
            vertices=mesh_points.reshape(-1, mesh_dimension), triangles=mesh_triangles.reshape(-1, 3),
            regions=np.asarray(mesh.regions, dtype=np.int32) if len(mesh.regions) else None,
            edges_flipped=message.retriangulated.edges_flipped,
            vertices_added=message.retriangulated.vertices_added)
    return ConvertResult(
        vertices=coordinates.reshape(vertex_count, dimension),
        quads=quads.reshape(quad_count, 4),
        triangles=triangles.reshape(triangle_count, 3),
        quad_sources=arrays["quad_sources"].reshape(quad_count, 2),
        triangle_sources=arrays["triangle_sources"],
        quad_regions=quad_regions,
        triangle_regions=triangle_regions,
        tagged_edges=tagged_edges.reshape(-1, 2),
        tagged_edge_tags=tags,
        metrics={f.name: getattr(message.metrics, f.name) for f in message.metrics.DESCRIPTOR.fields},
        timings_ms={timing.stage: timing.ms for timing in message.stage_timings},
        total_ms=message.total_ms,
        warnings=list(message.warnings),
        request_id=message.request_id,
        retriangulated=retriangulated,
    )


def _first_line(path):
    with open(path, encoding="utf-8") as file:
        token = file.readline().strip()
    if not token:
        raise ValueError(f"{path}: the first line holds no token")
    return token


def _pem(value):
    """PEM bytes from bytes or a file path; None stays None."""
    if value is None or isinstance(value, bytes):
        return value
    with open(value, "rb") as file:
        return file.read()
