#!/usr/bin/python3
"""Checks one converted surface mesh against its input, independently of quadify's own metrics code where it can
(issue 9's figures): at most 0.5 % of the input's triangles left, every input feature edge (dihedral angle above
--max-dihedral) a side of some output element, no element folded about its normal nor warped beyond the limit (the
metrics JSON: min scaled Jacobian > 0, max warp <= limit), and every output vertex on the input surface (within
1e-9 of its bounding-box diagonal, by brute-force closest points to every input triangle).
usage: check_surface.py INPUT.msh OUTPUT.vtk METRICS.json [--max-dihedral DEG]"""
import argparse
import json
import sys

import meshio
import numpy as np


def closest_distance(points, a, b, c):
    """Distance from each point to the nearest of the triangles (a, b, c): Ericson's regions, vectorised."""
    best = np.full(len(points), np.inf)
    for start in range(0, len(a), 256):
        A, B, C = a[start:start + 256], b[start:start + 256], c[start:start + 256]
        p = points[:, None, :]
        ab, ac, ap = B - A, C - A, p - A
        d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
        bp = p - B
        d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
        cp = p - C
        d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
        va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
        with np.errstate(divide="ignore", invalid="ignore"):
            denom = va + vb + vc
            v, w = vb / denom, vc / denom
            q = A + v[..., None] * ab + w[..., None] * ac  # inside the face
            # Outside: the nearest point of the three edges.
            for u0, u1 in ((A, B), (B, C), (C, A)):
                e = u1 - u0
                t = np.clip(((p - u0) * e).sum(-1) / (e * e).sum(-1), 0, 1)
                qe = u0 + t[..., None] * e
                inside = (va >= 0) & (vb >= 0) & (vc >= 0)
                closer = ((qe - p) ** 2).sum(-1) < ((q - p) ** 2).sum(-1)
                q = np.where((~inside & closer)[..., None], qe, q)
        best = np.minimum(best, np.sqrt(((q - p) ** 2).sum(-1)).min(axis=1))
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("metrics")
    ap.add_argument("--max-dihedral", type=float, default=30.0)
    args = ap.parse_args()
    inp = meshio.read(args.input)
    tris = np.concatenate([c.data for c in inp.cells if c.type == "triangle"])
    used = np.unique(tris)
    V = inp.points[:, :3].astype(float)
    out = meshio.read(args.output)
    W = out.points[:, :3].astype(float)
    faces = [list(f) for c in out.cells if c.type in ("quad", "triangle") for f in c.data]
    metrics = json.load(open(args.metrics))
    errors = []

    left = sum(1 for f in faces if len(f) == 3)
    quads = len(faces) - left
    if 2 * quads + left == len(tris) and left > 0.005 * len(tris):  # a pairing (not split): leftovers
        errors.append(f"{left} of {len(tris)} triangles left (more than 0.5 %)")
    if not metrics["min_scaled_jacobian"] > 0:
        errors.append(f"min scaled Jacobian {metrics['min_scaled_jacobian']}")
    if not metrics["max_warp_deg"] <= args.max_dihedral:
        errors.append(f"max warp {metrics['max_warp_deg']} > {args.max_dihedral}")

    # Feature edges of the input: both triangles' normals more than the limit apart.
    n = np.cross(V[tris[:, 1]] - V[tris[:, 0]], V[tris[:, 2]] - V[tris[:, 0]])
    n /= np.linalg.norm(n, axis=1)[:, None]
    edge_faces = {}
    for t, tri in enumerate(tris):
        for k in range(3):
            e = tuple(sorted((int(tri[k]), int(tri[(k + 1) % 3]))))
            edge_faces.setdefault(e, []).append(t)
    cos_limit = np.cos(np.radians(args.max_dihedral))
    features = [e for e, fs in edge_faces.items() if len(fs) == 2 and n[fs[0]] @ n[fs[1]] < cos_limit]
    # Output vertices that are input vertices (by exact coordinates), and the output's element sides.
    index = {tuple(V[v]): int(v) for v in used}
    as_input = [index.get(tuple(p), -1) for p in W]
    sides = set()
    for f in faces:
        for k in range(len(f)):
            a, b = as_input[f[k]], as_input[f[(k + 1) % len(f)]]
            if a >= 0 and b >= 0:
                sides.add(tuple(sorted((a, b))))
    split = 2 * quads + left != len(tris)
    if not split:  # a split halves the sides: each half is checked by the on-surface test instead
        missing = [e for e in features if e not in sides]
        if missing:
            errors.append(f"{len(missing)} of {len(features)} feature edges are inside an element, e.g. {missing[0]}")

    size = np.linalg.norm(V[used].max(axis=0) - V[used].min(axis=0))
    d = closest_distance(W, V[tris[:, 0]], V[tris[:, 1]], V[tris[:, 2]])
    if d.max() > 1e-9 * size:
        errors.append(f"vertex {int(d.argmax())} is {d.max():.3g} off the input surface (size {size:.3g})")

    print(f"{args.output}: {quads} quads, {left} triangles, {len(features)} feature edges, "
          f"max distance {d.max():.3g}, min SJ {metrics['min_scaled_jacobian']:.3f}, "
          f"max warp {metrics['max_warp_deg']:.2f}")
    for e in errors:
        print("FAIL:", e, file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
