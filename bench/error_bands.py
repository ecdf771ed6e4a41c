#!/usr/bin/python3
"""Where a quad mesh's mean e_g and e_d come from: its quads in bands by how far they lie from the boundary and by
how much the element size changes around them, each band's count, means and share of the sums.

  bench/error_bands.py MESH --field SPEC [--quadify build/client/quadify] [--rings 4] [--json OUT.json]

The figures are `quadify metrics MESH --field SPEC --elements-csv` (each quad's own e_g and e_d, so the bands' sums
are the summary's means times the quad count). The bands:
- ring: the fewest element edges from a quad's nearest corner to the boundary (0: a corner on it), RINGS and beyond
  pooled; the boundary is the edges of one element only;
- size step: the largest over the smallest √area of the elements that share a corner with the quad (itself
  included): 1 in a uniform patch, about 2 beside a 2:1 step of the element size.
Used in docs/QUALITY.md (session 23) on remesh's outputs: under a field oblique to the walls the plates' error sits in
the four rings along the boundary, and the airfoils' e_d under the boundary field beside the size steps.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
from collections import deque

import meshio
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
STEPS = [(1.0, 1.3), (1.3, 1.6), (1.6, 2.2), (2.2, float("inf"))]


def element_figures(quadify, mesh, field, tmp):
    path = os.path.join(tmp, "elements.csv")
    run = subprocess.run([quadify, "metrics", mesh, "--field", field, "--elements-csv", path],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"quadify metrics failed ({run.returncode}): {run.stderr.strip()}")
    rows = [r for r in csv.DictReader(open(path)) if r["type"] == "quad"]
    return (np.array([float(r["e_g"] or "nan") for r in rows]), np.array([float(r["e_d"] or "nan") for r in rows]),
            run.stdout.strip())


def bands(points, quads, triangles, rings):
    """Per quad: its ring (0 … rings, the last pooled) and its size step."""
    elements = [list(q) for q in quads] + [list(t) for t in triangles]
    edge_count = {}
    for e in elements:
        for k in range(len(e)):
            key = (min(e[k], e[k - 1]), max(e[k], e[k - 1]))
            edge_count[key] = edge_count.get(key, 0) + 1
    neighbours = [[] for _ in range(len(points))]
    for a, b in edge_count:
        neighbours[a].append(b)
        neighbours[b].append(a)
    depth = np.full(len(points), -1)
    queue = deque()
    for (a, b), count in edge_count.items():
        for v in (a, b):
            if count == 1 and depth[v] < 0:
                depth[v] = 0
                queue.append(v)
    while queue:
        v = queue.popleft()
        for w in neighbours[v]:
            if depth[w] < 0:
                depth[w] = depth[v] + 1
                queue.append(w)
    ring = np.array([min(rings, min(depth[v] for v in q)) for q in quads])

    def size(e):
        c = points[e]
        x, y = c[:, 0], c[:, 1]
        return np.sqrt(0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))

    sizes = np.array([size(e) for e in elements])
    at_vertex = [[] for _ in range(len(points))]
    for i, e in enumerate(elements):
        for v in e:
            at_vertex[v].append(i)
    step = np.ones(len(quads))
    for i, q in enumerate(quads):
        around = sizes[sorted({j for v in q for j in at_vertex[v]})]
        step[i] = around.max() / around.min() if around.min() > 0 else float("inf")
    return ring, step


def summarize(label, members, e_g, e_d):
    n = len(e_g)
    k = members & ~np.isnan(e_g)
    if not k.any():
        return {"band": label, "quads": 0}
    return {"band": label, "quads": int(k.sum()), "share_of_quads": float(k.sum() / n),
            "e_g": float(e_g[k].mean()), "e_d": float(e_d[k].mean()),
            "share_of_e_g": float(e_g[k].sum() / np.nansum(e_g)), "share_of_e_d": float(e_d[k].sum() / np.nansum(e_d))}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mesh")
    parser.add_argument("--field", required=True)
    parser.add_argument("--quadify", default=os.path.join(HERE, "..", "build", "client", "quadify"))
    parser.add_argument("--rings", type=int, default=4)
    parser.add_argument("--json")
    args = parser.parse_args()
    mesh = meshio.read(args.mesh)
    points = mesh.points[:, :2]
    quads = np.vstack([c.data for c in mesh.cells if c.type == "quad"] or [np.zeros((0, 4), int)])
    triangles = np.vstack([c.data for c in mesh.cells if c.type == "triangle"] or [np.zeros((0, 3), int)])
    with tempfile.TemporaryDirectory() as tmp:
        e_g, e_d, summary = element_figures(args.quadify, args.mesh, args.field, tmp)
    if len(e_g) != len(quads):
        sys.exit(f"quadify metrics measured {len(e_g)} quads, meshio read {len(quads)}")
    ring, step = bands(points, quads, triangles, args.rings)
    out = {"mesh": args.mesh, "field": args.field, "summary": summary, "rings": [], "size_steps": []}
    for r in range(args.rings + 1):
        out["rings"].append(summarize(f"ring {r}" + ("+" if r == args.rings else ""), ring == r, e_g, e_d))
    for lo, hi in STEPS:
        out["size_steps"].append(summarize(f"size step [{lo:g}, {hi:g})", (step >= lo) & (step < hi), e_g, e_d))
    print(f"{args.mesh}, field {args.field}: {summary}")
    for row in out["rings"] + out["size_steps"]:
        if row["quads"] == 0:
            print(f"  {row['band']:24} no quads")
            continue
        print(f"  {row['band']:24} {row['quads']:7} quads ({100 * row['share_of_quads']:4.1f} %)  e_g {row['e_g']:.4f} "
              f"e_d {row['e_d']:.4f}  of the sums: e_g {100 * row['share_of_e_g']:4.1f} %, "
              f"e_d {100 * row['share_of_e_d']:4.1f} %")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
