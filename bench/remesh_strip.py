#!/usr/bin/python3
"""Remesh's boundary strip (issue 13): greedy's leftovers on the remeshed triangulation, and what repair and the
paper's mesh 1B recipe make of it, on bench/quality.py's cached gmsh meshes.

  bench/remesh_strip.py [--build build] [--meshes DIR] [--sizes 1k,10k] [--fields uniform:30,circular,boundary]
                        [--json OUT.json] [--markdown] [--compare BEFORE.json]

For every mesh NAME_SIZE.msh in DIR (made by bench/quality.py; its .msh.json gives the bounding box, whose centre
is circular's) and field, against a quadify-server it starts on a free loopback port:
  1. `convert --pairing repair --retriangulate remesh --write-retriangulated RT`  -> repair's e_g, e_d, triangles, least scaled Jacobian;
  2. `convert RT --pairing greedy`                                                -> greedy's leftovers on RT;
  3. `convert --pairing repair --retriangulate remesh --all-quad --smooth 5`      -> e_g, e_d, least scaled Jacobian.
The figures are the convert's own metrics (--metrics-json). Prints one row per mesh and field, and the means.
--compare BEFORE.json (a --json of an earlier run, e.g. of another build): the markdown table before -> after per
row, the means of both, and on how many rows repair's e_g and the smoothed e_g moved by more than 1 % either way.
"""
import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
NAMES = ["plate_hole_frontal", "plate_hole_delaunay", "l_shape_frontal", "l_shape_odd", "annulus_frontal",
         "graded_square_frontal", "graded_square_delaunay", "airfoil_frontal", "airfoil_delaunay"]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def convert(quadify, server, source, out, spec, extra, tmp):
    metrics = os.path.join(tmp, "m.json")
    cmd = [quadify, "convert", source, "-o", out, "--server", server, "--field", spec, "--metrics-json", metrics]
    done = subprocess.run(cmd + extra, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd + extra)}: {done.stderr.strip()}")
    with open(metrics) as f:
        return json.load(f)


def compare(before, rows, fields):
    """The markdown table before -> after of the rows `before` also has, then per field the means and the moves."""
    rows = [x for x in rows if (x["mesh"], x["field"]) in before]
    print("\n| mesh | field | greedy left | repair e_g | repair e_d | all-quad+smooth 5 e_g | e_d |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for x in rows:
        b = before[(x["mesh"], x["field"])]
        cells = [f"{b['greedy_left']} → {x['greedy_left']}"]
        cells += [f"{b[k]:.4f} → {x[k]:.4f}" for k in ("repair_e_g", "repair_e_d", "smooth_e_g", "smooth_e_d")]
        print(f"| {x['mesh']} | {x['field']} | " + " | ".join(cells) + " |")
    print()
    for field in fields:
        sel = [x for x in rows if x["field"] == field]
        if not sel:
            continue
        old = [before[(x["mesh"], x["field"])] for x in sel]

        def left(xs):
            return 100 * sum(x["greedy_left"] for x in xs) / sum(x["triangulation"] for x in xs)

        def mean(xs, k):
            return sum(x[k] for x in xs) / len(xs)

        def moves(k):
            better = sum(1 for a, b in zip(old, sel) if b[k] < 0.99 * a[k])
            worse = sum(1 for a, b in zip(old, sel) if b[k] > 1.01 * a[k])
            return f"better on {better}, worse on {worse}"
        print(f"- {field} ({len(sel)} meshes): greedy left {left(old):.2f} → {left(sel):.2f} %; repair e_g "
              f"{mean(old, 'repair_e_g'):.4f} → {mean(sel, 'repair_e_g'):.4f} ({moves('repair_e_g')}), e_d "
              f"{mean(old, 'repair_e_d'):.4f} → {mean(sel, 'repair_e_d'):.4f}; all-quad + smooth 5 e_g "
              f"{mean(old, 'smooth_e_g'):.4f} → {mean(sel, 'smooth_e_g'):.4f} ({moves('smooth_e_g')}), e_d "
              f"{mean(old, 'smooth_e_d'):.4f} → {mean(sel, 'smooth_e_d'):.4f}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--meshes", default=os.path.join(ROOT, "build", "quality", "meshes"))
    p.add_argument("--sizes", default="1k,10k")
    p.add_argument("--fields", default="uniform:30,circular,boundary")
    p.add_argument("--names", default=",".join(NAMES))
    p.add_argument("--json", help="write the rows here")
    p.add_argument("--markdown", action="store_true", help="print a markdown table")
    p.add_argument("--compare", help="a --json of an earlier run: print before -> after")
    args = p.parse_args()
    quadify = os.path.join(args.build, "client", "quadify")
    for size in args.sizes.split(","):
        for name in args.names.split(","):
            path = os.path.join(args.meshes, f"{name}_{size}.msh")
            if not os.path.exists(path + ".json"):
                sys.exit(f"remesh_strip.py: no {path} (or its .json): bench/quality.py --sizes {size} makes and caches "
                         f"it under WORK/meshes (default build/quality/meshes); or pass --meshes DIR")
    port = free_port()
    server = subprocess.Popen([os.path.join(args.build, "server", "quadify-server"), "--listen", f"127.0.0.1:{port}"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    address = f"127.0.0.1:{port}"
    rows = []
    try:
        time.sleep(0.5)
        with tempfile.TemporaryDirectory() as tmp:
            for size in args.sizes.split(","):
                for name in args.names.split(","):
                    path = os.path.join(args.meshes, f"{name}_{size}.msh")
                    with open(path + ".json") as f:
                        x0, y0, x1, y1 = json.load(f)["bbox"]
                    for field in args.fields.split(","):
                        spec = f"circular:{(x0 + x1) / 2:g},{(y0 + y1) / 2:g}" if field == "circular" else field
                        rt, out = os.path.join(tmp, "rt.msh"), os.path.join(tmp, "out.msh")
                        remesh = ["--pairing", "repair", "--retriangulate", "remesh"]
                        r = convert(quadify, address, path, out, spec, remesh + ["--write-retriangulated", rt], tmp)
                        g = convert(quadify, address, rt, out, spec, ["--pairing", "greedy"], tmp)
                        s = convert(quadify, address, path, out, spec, remesh + ["--all-quad", "--smooth", "5"], tmp)
                        tris = 2 * g["quads"] + g["triangles"]
                        rows.append({"mesh": f"{name} {size}", "field": field, "triangulation": tris,
                                     "greedy_left": g["triangles"], "greedy_e_g": g["e_g"], "greedy_e_d": g["e_d"],
                                     "repair_left": r["triangles"], "repair_e_g": r["e_g"], "repair_e_d": r["e_d"],
                                     "smooth_e_g": s["e_g"], "smooth_e_d": s["e_d"],
                                     "repair_min_sj": r["min_scaled_jacobian"],
                                     "smooth_min_sj": s["min_scaled_jacobian"],
                                     "remesh_ms": r["timings_ms"].get("retriangulate", 0.0)})
                        x = rows[-1]
                        print(f"{x['mesh']:28} {field:10} tris {tris:6} greedy left {x['greedy_left']:4} "
                              f"({100 * x['greedy_left'] / tris:4.2f} %) | repair left {x['repair_left']:3} "
                              f"e_g {x['repair_e_g']:.4f} e_d {x['repair_e_d']:.4f} | all-quad+smooth e_g "
                              f"{x['smooth_e_g']:.4f} e_d {x['smooth_e_d']:.4f} | least SJ {x['repair_min_sj']:.4f}, "
                              f"smoothed {x['smooth_min_sj']:.4f}", flush=True)
    finally:
        server.terminate()
        server.wait()
    for field in args.fields.split(","):
        sel = [x for x in rows if x["field"] == field]
        if not sel:
            continue
        mean = {k: sum(x[k] for x in sel) / len(sel) for k in sel[0] if isinstance(sel[0][k], float)}
        left = sum(x["greedy_left"] for x in sel) / sum(x["triangulation"] for x in sel)
        met = sum(1 for x in sel if x["repair_e_g"] <= 0.10 and x["repair_e_d"] <= 0.06 and x["smooth_e_g"] <= 0.05
                  and x["smooth_e_d"] <= 0.05)
        print(f"mean {field:10}: greedy left {100 * left:.2f} % of triangles | repair e_g {mean['repair_e_g']:.4f} "
              f"e_d {mean['repair_e_d']:.4f} | all-quad+smooth e_g {mean['smooth_e_g']:.4f} e_d "
              f"{mean['smooth_e_d']:.4f} | least SJ {min(x['repair_min_sj'] for x in sel):.4f}, smoothed "
              f"{min(x['smooth_min_sj'] for x in sel):.4f}, rows under 0.2: "
              f"{sum(1 for x in sel if x['repair_min_sj'] < 0.2)}, smoothed {sum(1 for x in sel if x['smooth_min_sj'] < 0.2)}"
              + (f" | issue 13's boundary-field target met on {met} of {len(sel)}" if field == "boundary" else ""))
    if args.markdown:
        print("\n| mesh | field | greedy left | repair e_g | repair e_d | all-quad+smooth 5 e_g | e_d |")
        print("|---|---|---:|---:|---:|---:|---:|")
        for x in rows:
            print(f"| {x['mesh']} | {x['field']} | {x['greedy_left']} ({100 * x['greedy_left'] / x['triangulation']:.2f} %)"
                  f" | {x['repair_e_g']:.4f} | {x['repair_e_d']:.4f} | {x['smooth_e_g']:.4f} | {x['smooth_e_d']:.4f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    if args.compare:
        with open(args.compare) as f:
            before = {(x["mesh"], x["field"]): x for x in json.load(f)}
        compare(before, rows, args.fields.split(","))
    return 0


if __name__ == "__main__":
    sys.exit(main())
