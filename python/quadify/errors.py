"""The one exception every failed conversion raises, with the server's fault list decoded."""

from typing import List, NamedTuple

import grpc
from google.protobuf.message import DecodeError

from ._proto import quadify_pb2 as pb

_DETAILS_KEY = "grpc-status-details-bin"
_FAULT_REPORT_TYPE = "type.googleapis.com/" + pb.FaultReport.DESCRIPTOR.full_name


class Fault(NamedTuple):
    """One thing wrong with a request: `kind` as the proto's FaultKind without its prefix ("ZERO_AREA"), `index`
    the triangle, vertex, sample, grid point or tagged edge at fault as the kind says (-1: none), and a message."""

    kind: str
    index: int
    message: str

    def __str__(self):
        where = f" at {self.index}" if self.index >= 0 else ""
        return f"{self.kind}{where}: {self.message}"


class ConversionError(Exception):
    """A conversion failed: the server rejected it, it timed out, the server was unreachable, or its response
    was malformed.

    `code` is the grpc.StatusCode, `message` the status message; for INVALID_ARGUMENT, `faults` lists what the
    server found wrong (at most 100 of them; `total_faults` counts all)."""

    def __init__(self, code, message, faults=(), total_faults=None):
        self.code = code
        self.message = message
        self.faults: List[Fault] = list(faults)
        self.total_faults = len(self.faults) if total_faults is None else total_faults
        super().__init__(f"{code.name}: {message}")


def from_rpc_error(error: grpc.RpcError) -> ConversionError:
    """The ConversionError for a failed call, with the FaultReport from its grpc-status-details-bin trailer."""
    faults, total = [], None
    for key, value in error.trailing_metadata() or ():
        if key == _DETAILS_KEY:
            faults, total = _faults_of(value)
    return ConversionError(error.code(), error.details() or "", faults, total)


def _faults_of(status_bytes):
    try:
        status = pb.RpcStatus.FromString(status_bytes)  # wire-compatible with google.rpc.Status
    except DecodeError:
        return [], None
    for detail in status.details:
        if detail.type_url == _FAULT_REPORT_TYPE:
            try:
                report = pb.FaultReport.FromString(detail.value)
            except DecodeError:
                return [], None
            faults = [Fault(_kind_name(f.kind), f.index, f.message) for f in report.faults]
            return faults, max(report.total, len(faults))
    return [], None


def _kind_name(kind):
    try:
        return pb.FaultKind.Name(kind).removeprefix("FAULT_")
    except ValueError:  # a kind newer than these stubs
        return f"FAULT_{kind}"
