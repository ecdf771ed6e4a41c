"""A grpcio client with default settings sends a mesh of N zero-area triangles: it must get INVALID_ARGUMENT with the
first faults and the total in the trailers (not RESOURCE_EXHAUSTED for trailers over its 8 KiB metadata limit), and
the full report in the response when it sets faults_in_response.
usage: grpcio_faults.py ADDRESS N WORK_DIR"""
import sys

import grpc

import pystubs

address, n, work = sys.argv[1], int(sys.argv[2]), sys.argv[3]
pb2, pb2_grpc = pystubs.load(work + "/py")
request = pb2.ConvertRequest()
request.mesh.coordinates.extend(c for i in range(n + 2) for c in (float(i), 0.0))  # all on one line
request.mesh.triangles.extend(t + k for t in range(n) for k in range(3))

with grpc.insecure_channel(address) as channel:  # default options: 8 KiB of metadata
    stub = pb2_grpc.MeshConverterStub(channel)
    try:
        stub.Convert(request, timeout=60)
        sys.exit("an invalid mesh was converted")
    except grpc.RpcError as error:
        assert error.code() == grpc.StatusCode.INVALID_ARGUMENT, (error.code(), error.details()[:300])
        details = dict(error.trailing_metadata()).get("grpc-status-details-bin")
        assert details is not None, "no status details in the trailers"
        status = pb2.RpcStatus.FromString(details)
        report = pb2.FaultReport.FromString(status.details[0].value)
        assert report.total >= n, report.total
        assert 0 < len(report.faults) < 100, len(report.faults)
        assert [f.index for f in report.faults] == list(range(len(report.faults))), "not the first faults in order"
        assert all(f.kind == pb2.FAULT_ZERO_AREA for f in report.faults)
        assert f"{report.total} faults" in error.details(), error.details()[:200]
        first = len(report.faults)

    request.faults_in_response = True
    response = stub.Convert(request, timeout=60)
    assert response.HasField("faults") and response.faults.total == report.total, response.faults.total
    assert len(response.faults.faults) == response.faults.total and len(response.coordinates) == 0
    zero_area = sorted(f.index for f in response.faults.faults if f.kind == pb2.FAULT_ZERO_AREA)
    assert zero_area == list(range(n)), "not every triangle named once as zero-area"
print(f"grpcio, default settings: INVALID_ARGUMENT with {first} of {report.total} faults in the trailers; "
      f"{len(response.faults.faults)} in the response with faults_in_response")
