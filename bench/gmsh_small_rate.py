#!/usr/bin/python3
"""Issue 12's small-request figure side by side with gmsh: how many times a second gmsh 4.8's recombine() turns the
same small mesh into quads on this machine, with PROCESSES processes at once (default 2: the cores), each opening the
mesh file and recombining it in a loop for SECONDS. bench/small-requests converts the same mesh (make_mesh's perturbed
grid of TRIANGLES) through quadify's server; this is the peer's rate for it.

Each process sets what bench/quality.py's recombination sets (one thread, RecombineOptimizeTopology 0, the given
RecombinationAlgorithm: 0 simple, 1 blossom), then repeats: clear, open the file, recombine(). It reports how many
recombinations it finished and the median time of recombine() alone; the rates printed are the processes' total per
second (open included) and PROCESSES / median (recombine() alone).

Usage: bench/gmsh_small_rate.py [--build BUILD] [--triangles N | --mesh FILE] [--seconds S] [--processes P] [--algorithms 0,1]
Needs /usr/bin/python3 (Debian's python3-gmsh).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def child(mesh, algorithm, seconds):
    """One process's loop; prints its count and recombine() times as JSON."""
    import gmsh
    gmsh.initialize(["gmsh_small_rate"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", 1)
    times, quads = [], 0
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        gmsh.clear()
        gmsh.open(mesh)
        gmsh.option.setNumber("Mesh.RecombinationAlgorithm", algorithm)
        gmsh.option.setNumber("Mesh.RecombineOptimizeTopology", 0)
        t0 = time.perf_counter()
        gmsh.model.mesh.recombine()
        times.append(time.perf_counter() - t0)
        if len(times) == 1:  # the first result, checked: quads were made
            types, tags, _ = gmsh.model.mesh.getElements(2)
            quads = sum(len(g) for t, g in zip(types, tags)
                        if gmsh.model.mesh.getElementProperties(t)[0] == "Quadrilateral 4")
    gmsh.finalize()
    print(json.dumps({"count": len(times), "median_ms": 1000 * statistics.median(times), "quads": quads}))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"), help="where bench/make_mesh is")
    parser.add_argument("--triangles", type=int, default=2000)
    parser.add_argument("--mesh", help="this mesh file instead of make_mesh's grid of --triangles")
    parser.add_argument("--seconds", type=float, default=10)
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--algorithms", default="0,1")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        mesh = args.mesh or os.path.join(work, "mesh.msh")
        if not args.mesh:
            subprocess.run([os.path.join(args.build, "bench", "make_mesh"), str(args.triangles), mesh], check=True,
                           stdout=subprocess.DEVNULL)
        for algorithm in [int(a) for a in args.algorithms.split(",")]:
            children = [subprocess.Popen([sys.executable, os.path.abspath(__file__), "_child", mesh, str(algorithm),
                                          str(args.seconds)], stdout=subprocess.PIPE, text=True)
                        for _ in range(args.processes)]
            results = []
            for c in children:
                out, _ = c.communicate(timeout=args.seconds + 120)
                if c.returncode != 0:
                    sys.exit(f"gmsh_small_rate: a gmsh process failed (exit {c.returncode})")
                results.append(json.loads(out))
            if any(r["quads"] == 0 for r in results):
                sys.exit("gmsh_small_rate: recombine() made no quads")
            median = statistics.median(r["median_ms"] for r in results)
            total = sum(r["count"] for r in results)
            print(f"gmsh recombine() algorithm {algorithm}, {args.mesh or f'make_mesh {args.triangles}'}, {args.processes} processes, "
                  f"{args.seconds:g} s: {total / args.seconds:.0f}/s with the file's open, "
                  f"{args.processes * 1000 / median:.0f}/s recombine() alone (median {median:.3f} ms, "
                  f"{results[0]['quads']} quads)")


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "_child":
        child(sys.argv[2], int(sys.argv[3]), float(sys.argv[4]))
    else:
        main()
