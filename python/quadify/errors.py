"""The one exception every failed conversion raises, with the server's fault list decoded."""

from typing import List, NamedTuple

import grpc
from google.protobuf.message import DecodeError

from ._proto import quadify_pb2 as pb

_DETAILS_KEY = "grpc-status-details-bin"
_FAULT_REPORT_TYPE = "type.googleapis.com/" + pb.FaultReport.DESCRIPTOR.full_name
_MESSAGE_FAULTS = 10  # faults spelt out in the message of a from_fault_report error


class Fault(NamedTuple):
    """One thing wrong with a request: `kind` as the proto's FaultKind without its prefix ("ZERO_AREA"), `index`
    the triangle, vertex, sample, grid point or tagged edge at fault as the kind says (-1: none), and a message."""

    kind: str
    index: int
    message: str

    def __str__(self):  # as the server's status message lists it
        where = f" {self.index}" if self.index >= 0 else ""
        return f"{self.kind}{where}: {self.message}"


class ConversionError(Exception):
    """A conversion failed: the server rejected it, it timed out, the server was unreachable, or its response
    was malformed.

    `code` is the grpc.StatusCode, `message` the status message; for INVALID_ARGUMENT, `faults` lists what the
    server found wrong (up to 100 of them, or only the first few when the client asked for them in the status
    trailers: Client.convert(all_faults=False)), and `total_faults` counts all."""

    def __init__(self, code, message, faults=(), total_faults=None):
        self.code = code
        self.message = message
        self.faults: List[Fault] = list(faults)
        self.total_faults = len(self.faults) if total_faults is None else total_faults
        super().__init__(f"{code.name}: {message}")


def from_fault_report(report) -> ConversionError:
    """The INVALID_ARGUMENT ConversionError for a FaultReport the server sent in its response (faults_in_response):
    every fault listed there, and a message as the server's status gives it (the total and the first faults)."""
    faults = [Fault(_kind_name(f.kind), f.index, f.message) for f in report.faults]
    total = max(report.total, len(faults))
    lines = [f"{total} fault{'' if total == 1 else 's'} in the request", *map(str, faults[:_MESSAGE_FAULTS])]
    if total > _MESSAGE_FAULTS:
        lines.append(f"… and {total - _MESSAGE_FAULTS} more (the exception's faults list up to {len(faults)})")
    return ConversionError(grpc.StatusCode.INVALID_ARGUMENT, "\n".join(lines), faults, total)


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
