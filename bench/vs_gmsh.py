#!/usr/bin/python3
"""Issue 12's figures side by side with gmsh 4.8's recombine() on the same mesh file, run after run (the ratio is
what holds on a noisy machine). Each run, in turn:
  fresh:  a new quadify-server (--threads 1, all cores for the conversion; its default warm-up, or --server-args),
          the time from its start to SERVING (its port line, printed once the warm-up is done), then its FIRST
          call: the core's total (timings_ms.total of --metrics-json) and the whole `quadify convert MESH -o
          OUT.vtk` call (wall clock);
  warm:   a second call to that server: the same two figures; and its peak memory (VmHWM) after both calls;
  gmsh:   gmsh's recombine() of the same file (bench/quality.py's child: Mesh.RecombinationAlgorithm ALG,
          RecombineOptimizeTopology 0, one thread), the wall time of recombine() alone.
usage: vs_gmsh.py --build BUILD --mesh MESH [--runs N] [--pairing P] [--field SPEC] [--algorithms 0,1]
                  [--binary] [--gmsh-timeout S] [--work DIR] [--server-args="--prefault-mb 0"]
Prints one line per run and the medians, with quadify / gmsh ratios run by run."""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def start_server(build, log, extra):
    """The server, its port, and the ms from its start to SERVING (the port line comes after the warm-up)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen([os.path.join(build, "server", "quadify-server"), "--listen", "127.0.0.1:0",
                             "--threads", "1", "--max-triangles", "100000000", "--max-message-mb", "2047", *extra],
                            stdout=subprocess.PIPE, stderr=log, text=True)
    for line in proc.stdout:
        match = re.match(r"quadify-server listening on port (\d+)", line)
        if match:
            return proc, int(match.group(1)), (time.perf_counter() - t0) * 1000
    raise SystemExit("vs_gmsh.py: the server did not start")


def peak_kib(pid):
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    return 0


def convert(args, port, out, metrics):
    command = [os.path.join(args.build, "client", "quadify"), "convert", args.mesh, "-o", out, "--server",
               f"127.0.0.1:{port}", "--pairing", args.pairing, "--field", args.field, "--metrics-json", metrics]
    if args.binary:
        command.append("--binary")
    t0 = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = (time.perf_counter() - t0) * 1000
    with open(metrics) as f:
        data = json.load(f)
    return {"wall": wall, "core": data["timings_ms"]["total"], "quads": data["quads"],
            "triangles": data["triangles"]}


def recombine(args, algorithm, work):
    out = os.path.join(work, f"gmsh{algorithm}.msh")
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "bench", "quality.py"), "_recombine", args.mesh,
                    str(algorithm), out], check=True, timeout=args.gmsh_timeout, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(out + ".json") as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--mesh", required=True)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--pairing", default="greedy")
    parser.add_argument("--field", default="uniform:30")
    parser.add_argument("--algorithms", default="0,1", help="gmsh recombination algorithms (0 simple, 1 blossom)")
    parser.add_argument("--binary", action="store_true", help="write the output .vtk binary")
    parser.add_argument("--gmsh-timeout", type=float, default=1800)
    parser.add_argument("--work")
    parser.add_argument("--server-args", default="", help="more quadify-server flags, one string")
    args = parser.parse_args()
    algorithms = [int(a) for a in args.algorithms.split(",") if a != ""]
    work = args.work or tempfile.mkdtemp(prefix="vs_gmsh-")
    os.makedirs(work, exist_ok=True)
    rows = []
    for run in range(args.runs):
        row = {}
        with open(os.path.join(work, "server.log"), "a") as log:
            server, port, row["ready_ms"] = start_server(args.build, log, args.server_args.split())
            try:
                out, metrics = os.path.join(work, "out.vtk"), os.path.join(work, "metrics.json")
                row["fresh"] = convert(args, port, out, metrics)
                row["warm"] = convert(args, port, out, metrics)
                row["peak_mib"] = peak_kib(server.pid) / 1024
            finally:
                server.terminate()
                server.wait()
        for algorithm in algorithms:
            row[f"gmsh{algorithm}"] = recombine(args, algorithm, work)
        rows.append(row)
        gmsh = "  ".join(f"gmsh alg {a} {row[f'gmsh{a}']['ms']:.0f} ms ({row[f'gmsh{a}']['quads']} quads, "
                         f"{row[f'gmsh{a}']['triangles']} triangles)" for a in algorithms)
        print(f"run {run + 1}: start to SERVING {row['ready_ms']:.0f} ms; fresh core {row['fresh']['core']:.0f} / call "
              f"{row['fresh']['wall']:.0f} ms; warm core "
              f"{row['warm']['core']:.0f} / call {row['warm']['wall']:.0f} ms ({row['warm']['quads']} quads, "
              f"{row['warm']['triangles']} triangles); server peak {row['peak_mib']:.0f} MiB; {gmsh}", flush=True)

    def median(values):
        return statistics.median(values)

    print(f"\nmedians of {args.runs} runs, {args.mesh}, pairing {args.pairing}, field {args.field}:")
    for key, label in (("fresh", "first call to a fresh server"), ("warm", "warm server")):
        print(f"  {label}: core {median([r[key]['core'] for r in rows]):.0f} ms, whole convert call "
              f"{median([r[key]['wall'] for r in rows]):.0f} ms")
    print(f"  start to SERVING {median([r['ready_ms'] for r in rows]):.0f} ms; first call from the server's start "
          f"{median([r['ready_ms'] + r['fresh']['wall'] for r in rows]):.0f} ms")
    print(f"  server peak memory {median([r['peak_mib'] for r in rows]):.0f} MiB")
    for a in algorithms:
        name = f"gmsh{a}"
        print(f"  gmsh recombine() algorithm {a}: {median([r[name]['ms'] for r in rows]):.0f} ms; run-by-run "
              f"ratios, warm core / gmsh: {median([r['warm']['core'] / r[name]['ms'] for r in rows]):.3f}, whole "
              f"convert call / gmsh: {median([r['warm']['wall'] / r[name]['ms'] for r in rows]):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
