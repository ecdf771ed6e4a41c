#!/usr/bin/python3
"""How long a refusal and a health check take as a client sees them, against a server that may be under load.

  bench/probe_latency.py PORT [N=150] [--triangles T=2049]

N rounds, 10 ms apart, each a Convert call of T triangles (index 0 repeated: over the server's --max-triangles,
which must be below T, it is refused once read, without a worker) and a grpc.health.v1.Health/Check. Prints one
line of percentiles (ms). docs/PERFORMANCE.md ("Inline by default") runs it beside bench/small_client's 16 chains
against `quadify-server --max-triangles 2048` to see how long those wait while small requests saturate the server.
"""
import argparse
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import grpc  # noqa: E402
import pystubs  # noqa: E402


def percentiles(ms):
    ms = sorted(ms)
    n = len(ms)
    return f"p50 {ms[n // 2]:.2f} p90 {ms[int(n * 0.9)]:.2f} p99 {ms[int(n * 0.99)]:.2f} max {ms[-1]:.2f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("port", type=int)
    parser.add_argument("rounds", type=int, nargs="?", default=150)
    parser.add_argument("--triangles", type=int, default=2049)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as stubs:
        pb2, pb2_grpc = pystubs.load(stubs)
        channel = grpc.insecure_channel(f"127.0.0.1:{args.port}")
        grpc.channel_ready_future(channel).result(timeout=10)
        stub = pb2_grpc.MeshConverterStub(channel)
        health = channel.unary_unary("/grpc.health.v1.Health/Check", request_serializer=lambda x: x,
                                     response_deserializer=lambda x: x)
        request = pb2.ConvertRequest()
        request.mesh.triangles.extend([0] * (3 * args.triangles))
        refused, checked = [], []
        for _ in range(args.rounds):
            start = time.perf_counter()
            try:
                stub.Convert(request, timeout=10)
                sys.exit("probe_latency.py: the probe was converted; start the server with --max-triangles below "
                         f"{args.triangles}")
            except grpc.RpcError as e:
                if e.code() != grpc.StatusCode.RESOURCE_EXHAUSTED:
                    sys.exit(f"probe_latency.py: expected RESOURCE_EXHAUSTED, got {e.code()}: {e.details()}")
            refused.append(1000 * (time.perf_counter() - start))
            time.sleep(0.01)
            start = time.perf_counter()
            health(b"", timeout=10)  # an empty HealthCheckRequest: the server as a whole
            checked.append(1000 * (time.perf_counter() - start))
            time.sleep(0.01)
    print(f"refusal {percentiles(refused)}; health {percentiles(checked)} ms ({args.rounds} of each)")


if __name__ == "__main__":
    main()
