#!/usr/bin/env python3
"""A burst of concurrent conversions against a small server: every request must succeed or be refused with
RESOURCE_EXHAUSTED ("server busy") at once, and the server's peak memory must stay within what its admitted
requests need.

Three fresh servers, each with --threads T --max-queue Q:
  reference  exactly T + Q concurrent requests (all admitted): its peak resident memory (VmHWM) is the budget;
  burst      N concurrent requests: at most T + Q admitted at a time, the rest refused;
  unbounded  the same burst with --max-queue N, for comparison: what the budget prevents.
A refusal's latency is measured by the client (send to status) and by the server (its log line's ms=).

usage: admission_burst.py SERVER_BIN [--requests N] [--grid G] [--threads T] [--max-queue Q] [--json FILE]
       [--refusal-ms MS] [--probe-ms MS] [--client-ms MS] [--cpp-client BURST_CLIENT_BIN] [--no-unbounded]
The server decides on a call when its metadata arrives, before reading the request, so a refused request is never
received: the memory budget is the reference's peak (what the admitted requests need) plus each connection's
buffers (256 KiB allowed each), with nothing for the refused requests' bytes.
Refusal latency: the server's own (its log line's ms=, from the call's arrival), the burst's as the client sees
it (send to status), and that of probes: single requests on a warm channel while the admitted ones still run. The
burst's client is Python (64 threads of one interpreter) or, with --cpp-client, bench/burst_client (C++ threads);
on a 2-core machine either shares the cores with the admitted conversions.
Exit 1 when a request ends with another status, the server takes longer than --refusal-ms to refuse (a probe
longer than --probe-ms, a burst refusal as the client sees it longer than --client-ms), or the burst's peak memory
passes the budget.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time

import grpc

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import pystubs  # noqa: E402

METHOD = "/quadify.v1.MeshConverter/Convert"


def grid_request(pb2, n):
    """An n × n grid of unit squares, two triangles each (2 n² triangles)."""
    request = pb2.ConvertRequest()
    request.mesh.coordinates.extend(c for j in range(n + 1) for i in range(n + 1) for c in (float(i), float(j)))
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            request.mesh.triangles.extend((a, a + 1, a + n + 2, a, a + n + 2, a + n + 1))
    return request


class Server:
    def __init__(self, binary, work, *flags):
        self.err_path = os.path.join(work, f"server-{time.monotonic_ns()}.err")
        self.err = open(self.err_path, "w")
        self.process = subprocess.Popen([binary, "--listen", "127.0.0.1:0", *flags], stdout=subprocess.PIPE,
                                        stderr=self.err, text=True)
        line = self.process.stdout.readline()
        match = re.match(r"quadify-server listening on port (\d+)", line)
        if not match:
            self.stop()
            sys.exit(f"the server did not start: {line!r}; {open(self.err_path).read()}")
        self.address = f"127.0.0.1:{match.group(1)}"

    def peak_kib(self):
        with open(f"/proc/{self.process.pid}/status") as status:
            return int(re.search(r"VmHWM:\s+(\d+) kB", status.read()).group(1))

    def server_ms(self, code):
        with open(self.err_path) as log:
            return [float(m.group(1)) for m in re.finditer(rf"ms=([0-9.]+) status={code}", log.read())]

    def stop(self):
        self.process.terminate()
        self.process.wait(timeout=60)
        self.err.close()


def burst(address, payload, count, with_probes, cpp_client=None, work=None):
    """count concurrent calls, each on its own channel, released together; [(code, client_ms)] per call."""
    results = [None] * count
    cpp_run = None
    if cpp_client:
        request_path = os.path.join(work, "request.bin")
        with open(request_path, "wb") as out:
            out.write(payload)
        count = 0  # no Python callers: the C++ client makes the burst, the probes below run beside it
    channels = [grpc.insecure_channel(address, options=[("grpc.max_send_message_length", -1),
                                                        ("grpc.max_receive_message_length", -1)])
                for _ in range(count)]
    for channel in channels:
        grpc.channel_ready_future(channel).result(timeout=30)
    go = threading.Barrier(count)

    def one(k):
        call = channels[k].unary_unary(METHOD)  # bytes in, bytes out: serialised once, up front
        go.wait()
        start = time.monotonic()
        try:
            call(payload, timeout=600)
            code = "OK"
        except grpc.RpcError as error:
            code = error.code().name
        results[k] = (code, (time.monotonic() - start) * 1000)

    # Probes: once the burst is in, single requests on a warm channel, one at a time, while the admitted ones
    # still run: the refusal latency without 63 other uploads competing for the same two cores.
    probes = []
    probe_channel = grpc.insecure_channel(address, options=[("grpc.max_send_message_length", -1)])
    grpc.channel_ready_future(probe_channel).result(timeout=30)

    def probe():
        call = probe_channel.unary_unary(METHOD)
        time.sleep(0.3)
        for _ in range(5):
            start = time.monotonic()
            try:
                call(payload, timeout=600)
                code = "OK"
            except grpc.RpcError as error:
                code = error.code().name
            probes.append((code, (time.monotonic() - start) * 1000))

    threads = [threading.Thread(target=one, args=(k,)) for k in range(count)]
    if with_probes:
        threads.append(threading.Thread(target=probe))
    if cpp_client:
        cpp_run = subprocess.Popen([cpp_client, address, request_path, str(len(results))], stdout=subprocess.PIPE,
                                   text=True)
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if cpp_run:
        out, _ = cpp_run.communicate(timeout=900)
        if cpp_run.returncode != 0:
            sys.exit(f"{cpp_client} failed with exit {cpp_run.returncode}")
        names = {code.value[0]: code.name for code in grpc.StatusCode}
        results = [(names.get(code, str(code)), ms) for code, ms in json.loads(out)["results"]]
    for channel in channels + [probe_channel]:
        channel.close()
    return results, probes


def run(binary, work, payload, count, threads, max_queue, with_probes=False, cpp_client=None):
    server = Server(binary, work, "--threads", str(threads), "--max-queue", str(max_queue))
    try:
        idle = server.peak_kib()
        results, probes = burst(server.address, payload, count, with_probes, cpp_client, work)
        return {"idle_kib": idle, "peak_kib": server.peak_kib(), "results": results, "probes": probes,
                "server_refusal_ms": server.server_ms("RESOURCE_EXHAUSTED")}
    finally:
        server.stop()


def control(binary, work, payload, tiny_payload, count, threads, max_queue, cpp_client=None):
    """The burst's refusals without their uploads: threads + max_queue requests of `payload` are admitted first
    (their own channels), then the other count − admitted arrive together as `tiny_payload`, all refused.
    Against the burst it separates what the refusal costs from what sending a large request costs the client."""
    server = Server(binary, work, "--threads", str(threads), "--max-queue", str(max_queue))
    try:
        admitted = threads + max_queue
        channels = [grpc.insecure_channel(address, options=[("grpc.max_send_message_length", -1),
                                                            ("grpc.max_receive_message_length", -1),
                                                            ("grpc.use_local_subchannel_pool", 1)])
                    for address in [server.address] * admitted]
        calls = [channel.unary_unary(METHOD).future(payload, timeout=600) for channel in channels]
        time.sleep(0.3)  # the admitted requests are in (their uploads take tens of milliseconds)
        results, _ = burst(server.address, tiny_payload, count - admitted, False, cpp_client, work)
        for call in calls:
            call.exception()
        for channel in channels:
            channel.close()
        return results
    finally:
        server.stop()


def summary(name, run_result):
    codes = {}
    for code, _ in run_result["results"]:
        codes[code] = codes.get(code, 0) + 1
    refused = sorted(ms for code, ms in run_result["results"] if code == "RESOURCE_EXHAUSTED")
    done = sorted(ms for code, ms in run_result["results"] if code == "OK")
    line = (f"{name:9s} statuses {codes}; peak memory {run_result['peak_kib'] / 1024:.0f} MiB "
            f"(idle {run_result['idle_kib'] / 1024:.0f} MiB)")
    if refused:
        line += (f"; refusals: client max {refused[-1]:.1f} ms, median {refused[len(refused) // 2]:.1f} ms, "
                 f"server max {max(run_result['server_refusal_ms'] or [0]):.1f} ms")
    if done:
        line += f"; successes {done[0]:.0f}–{done[-1]:.0f} ms"
    probed = sorted(ms for code, ms in run_result["probes"] if code == "RESOURCE_EXHAUSTED")
    if probed:
        line += f"; probes refused {len(probed)} of {len(run_result['probes'])}, max {probed[-1]:.1f} ms"
    print(line)
    return codes, refused, probed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("server_bin")
    parser.add_argument("--requests", type=int, default=64)
    parser.add_argument("--grid", type=int, default=224, help="grid size G: 2 G² triangles (224: 100 352)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--max-queue", type=int, default=4)
    parser.add_argument("--refusal-ms", type=float, default=50, help="bound on the server's refusal time; 0: none")
    parser.add_argument("--probe-ms", type=float, default=0,
                        help="bound on a probe's refusal as the client sees it (upload included); 0: none")
    parser.add_argument("--client-ms", type=float, default=0,
                        help="bound on a burst refusal as the client sees it (send to status); 0: none")
    parser.add_argument("--cpp-client", help="bench/burst_client: make the burst from C++ threads")
    parser.add_argument("--no-control", action="store_true", help="skip the burst of refusals without uploads")
    parser.add_argument("--no-unbounded", action="store_true", help="skip the comparison without admission")
    parser.add_argument("--json")
    args = parser.parse_args()

    work = tempfile.mkdtemp(prefix="quadify-burst-")
    pb2, _ = pystubs.load(os.path.join(work, "py"))
    payload = grid_request(pb2, args.grid).SerializeToString()
    print(f"{args.requests} concurrent requests of {2 * args.grid ** 2} triangles ({len(payload) / 2**20:.1f} MiB "
          f"each) against --threads {args.threads} --max-queue {args.max_queue}")
    admitted = args.threads + args.max_queue
    reference = run(args.server_bin, work, payload, admitted, args.threads, args.max_queue)
    burst_run = run(args.server_bin, work, payload, args.requests, args.threads, args.max_queue, with_probes=True,
                    cpp_client=args.cpp_client)
    ref_codes, _, _ = summary("reference", reference)
    codes, refused, probed = summary("burst", burst_run)
    control_results = None
    if not args.no_control:
        tiny = grid_request(pb2, 3).SerializeToString()
        control_results = control(args.server_bin, work, payload, tiny, args.requests, args.threads, args.max_queue,
                                  args.cpp_client)
        tiny_refused = sorted(ms for code, ms in control_results if code == "RESOURCE_EXHAUSTED")
        if tiny_refused:
            print(f"control   the burst's other {len(control_results)} requests sent as 18 triangles "
                  f"({len(tiny)} bytes) while {admitted} large ones are admitted: {len(tiny_refused)} refused, "
                  f"client max {tiny_refused[-1]:.1f} ms, median {tiny_refused[len(tiny_refused) // 2]:.1f} ms")
    unbounded = None
    if not args.no_unbounded:
        unbounded = run(args.server_bin, work, payload, args.requests, args.threads, args.requests)
        summary("unbounded", unbounded)

    problems = []
    if ref_codes != {"OK": admitted}:
        problems.append(f"the reference's {admitted} requests were not all admitted: {ref_codes}")
    unexpected = {c: n for c, n in codes.items() if c not in ("OK", "RESOURCE_EXHAUSTED")}
    if unexpected:
        problems.append(f"unexpected statuses: {unexpected}")
    if codes.get("OK", 0) < admitted or not refused:
        problems.append(f"expected at least {admitted} successes and some refusals, got {codes}")
    unexpected_probes = [c for c, _ in burst_run["probes"] if c not in ("OK", "RESOURCE_EXHAUSTED")]
    if unexpected_probes:
        problems.append(f"unexpected probe statuses: {unexpected_probes}")
    server_max = max(burst_run["server_refusal_ms"] or [0])
    if args.refusal_ms > 0 and server_max > args.refusal_ms:
        problems.append(f"the server took {server_max:.1f} ms > {args.refusal_ms} ms to refuse")
    if args.probe_ms > 0 and probed and probed[-1] > args.probe_ms:
        problems.append(f"a probe's refusal took {probed[-1]:.1f} ms > {args.probe_ms} ms (client side)")
    if args.client_ms > 0 and refused and refused[-1] > args.client_ms:
        problems.append(f"a burst refusal took {refused[-1]:.1f} ms > {args.client_ms} ms (client side)")
    # The budget: what the admitted requests need (the reference's peak) plus each connection's buffers (about
    # 256 KiB). A refused request is refused before it is read, so its bytes cost nothing.
    budget_kib = reference["peak_kib"] + args.requests * 256
    print(f"budget    {budget_kib / 1024:.0f} MiB = reference peak + {args.requests} connections' buffers "
          f"(256 KiB each); refused requests are never read")
    if burst_run["peak_kib"] > budget_kib:
        problems.append(f"burst peak {burst_run['peak_kib']} KiB > budget {budget_kib:.0f} KiB")
    if args.json:
        with open(args.json, "w") as out:
            json.dump({"requests": args.requests, "triangles": 2 * args.grid ** 2, "threads": args.threads,
                       "max_queue": args.max_queue, "reference": reference, "burst": burst_run,
                       "unbounded": unbounded, "control": control_results, "budget_kib": budget_kib, "problems": problems}, out, indent=1)
    for problem in problems:
        print("FAIL: " + problem)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
