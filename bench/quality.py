#!/usr/bin/python3
"""Quality and speed of quadify's pairings against gmsh's own recombination (issue 4); writes docs/QUALITY.md.

  bench/quality.py [--quick] [--sizes 1k,10k,100k,1M] [--work build/quality] [--build build-quality]

1. Generates gmsh meshes (triangles only, msh 4.1; one thread, fixed seed, so the same on every run) and caches
   them under WORK/meshes: a plate with a hole, an L-shape, an annulus, a graded square and a NACA 0012 airfoil
   in a box, with gmsh's frontal-Delaunay (algorithm 6) and Delaunay (5) mesher. The size of every geometry is
   scaled so its triangle count comes near each nominal size, and the number of boundary nodes is nudged to
   make the triangle count even (gmsh's blossom refuses an odd surface), odd for `l_shape_odd`.
2. Starts quadify-server on a free loopback port and, for every mesh, field (uniform:30, circular about the
   domain centre, boundary) and pairing (greedy, repair, optimal), smoothed (--smooth 5) and not, runs
   `quadify convert --metrics-json` and measures the written mesh with `quadify metrics --field SPEC`.
3. Recombines the very same triangles with gmsh (Mesh.RecombinationAlgorithm 0 simple, 1 blossom;
   gmsh.model.mesh.recombine()), times it, checks the vertices are untouched, writes the result and measures it
   with the same `quadify metrics`.
4. Issue 13: converts with `--retriangulate flip` and `--retriangulate remesh` (then repair) too, checks on the
   written triangulation (`--write-retriangulated`, read with meshio) what they kept of the input, and regenerates
   each geometry with gmsh's own quad pipeline (Mesh.Algorithm 8 + blossom) for comparison (`--retriangulations`,
   `--quadmesh-max`).
5. Writes the machine, the command, one table per mesh and the targets of issues 4 and 13, evaluated from the
   numbers.

Every figure in the tables comes from `quadify metrics`; quadify's time is `timings_ms.total` of the convert
JSON (the core's whole conversion), gmsh's is the wall time of recombine() alone. gmsh runs in child processes
of this script (`_generate`, `_recombine`) so that every step has a timeout. Needs /usr/bin/python3 (gmsh).
"""
import argparse
import datetime
import json
import math
import os
import platform
import queue
import re
import shlex
import signal
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# name -> (geometry, gmsh 2D algorithm, parity of the triangle count: 0 even, 1 odd)
MESHES = {
    "plate_hole_frontal": ("plate_hole", 6, 0),
    "plate_hole_delaunay": ("plate_hole", 5, 0),
    "l_shape_frontal": ("l_shape", 6, 0),
    "l_shape_odd": ("l_shape_asym", 5, 1),
    "annulus_frontal": ("annulus", 6, 0),
    "graded_square_frontal": ("graded_square", 6, 0),
    "graded_square_delaunay": ("graded_square", 5, 0),
    "airfoil_frontal": ("airfoil", 6, 0),
    "airfoil_delaunay": ("airfoil", 5, 0),
}
# Meshes also made at the sizes above 20k (the rest stay small to keep the run near 20 minutes).
BIG_MESHES = ["plate_hole_frontal", "graded_square_delaunay", "airfoil_frontal"]
PAIRINGS = ["greedy", "repair", "optimal", "repair inf"]
# Method name → the convert flags it adds; "repair inf" (repair without bound or budget, the most quads any pairing
# can form) runs unsmoothed only: it is here for the leftovers-against-alignment trade-off, not a target of its own.
PAIRING_FLAGS = {"greedy": ["--pairing", "greedy"], "repair": ["--pairing", "repair"],
                 "optimal": ["--pairing", "optimal"], "repair inf": ["--pairing", "repair", "--repair-max-cost", "inf"]}
SMOOTH = 5
# Issue 13: the input triangulation changed before repair pairs it (method -> convert flags). Their smoothed rows add
# SMOOTHED_EXTRA: remesh's is the paper's mesh 1B recipe, all-quad split and smoothing.
RETRIANGULATIONS = {"flip": ["--pairing", "repair", "--retriangulate", "flip"],
                    "remesh": ["--pairing", "repair", "--retriangulate", "remesh"]}
SMOOTHED_EXTRA = {"remesh": ["--all-quad"]}
GMSH_QUAD = "gmsh alg8 blossom"  # gmsh's own field-aligned quad mesher, regenerated from the geometry
GMSH_TOPOLOGY_PASSES = 0  # Mesh.RecombineOptimizeTopology for recombine()


def parse_size(text):
    text = text.strip().lower()
    mult = {"k": 1000, "m": 1000000}.get(text[-1:], 1)
    return int(float(text[:-1] if mult > 1 else text) * mult)


def size_label(n):
    if n >= 1000000 and n % 1000000 == 0:
        return f"{n // 1000000}M"
    if n >= 1000 and n % 1000 == 0:
        return f"{n // 1000}k"
    return str(n)


# ---------------------------------------------------------------------------------------------- gmsh children

def gmsh_start(name):
    import gmsh
    gmsh.initialize(["quality"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", 1)
    gmsh.option.setNumber("Mesh.RandomSeed", 1)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 0)
    gmsh.option.setNumber("Mesh.SaveAll", 0)
    gmsh.model.add(name)
    return gmsh


def naca0012(n):
    """Closed NACA 0012 polygon, chord 1 from (0, 0), 2n points (cosine spacing), counter-clockwise."""
    pts = []
    for i in range(n + 1):
        x = 0.5 * (1 - math.cos(math.pi * i / n))
        t = 0.12 / 0.2 * (0.2969 * math.sqrt(x) - 0.1260 * x - 0.3516 * x ** 2 + 0.2843 * x ** 3 - 0.1036 * x ** 4)
        pts.append((x, t))
    lower = [(x, -t) for x, t in pts]  # leading edge -> trailing edge
    upper = [(x, t) for x, t in reversed(pts[1:-1])]  # trailing edge -> leading edge (without ends)
    return lower + upper


def graded_by_distance(gmsh, distance, fine, coarse, near, far):
    """gmsh's background mesh size: `fine` within `near` of what the Distance field `distance` measures from, `coarse`
    from `far` on, graded between (a Threshold field); the sizes at the boundary's points not extended inward."""
    field = gmsh.model.mesh.field
    threshold = field.add("Threshold")
    field.setNumber(threshold, "InField", distance)
    field.setNumber(threshold, "SizeMin", fine)
    field.setNumber(threshold, "SizeMax", coarse)
    field.setNumber(threshold, "DistMin", near)
    field.setNumber(threshold, "DistMax", far)
    field.setAsBackgroundMesh(threshold)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)


def build_geometry(gmsh, geometry, s):
    """Defines the geometry with every size multiplied by s; one physical surface (region 1)."""
    geo, occ = gmsh.model.geo, gmsh.model.occ
    if geometry == "plate_hole":
        plate = occ.addRectangle(0, 0, 0, 4, 2)
        hole = occ.addDisk(1.4, 1.0, 0, 0.5, 0.5)
        occ.cut([(2, plate)], [(2, hole)])
        occ.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.17 * s)
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.17 * s)
    elif geometry == "annulus":
        outer = occ.addDisk(0, 0, 0, 2.0, 2.0)
        inner = occ.addDisk(0, 0, 0, 1.0, 1.0)
        occ.cut([(2, outer)], [(2, inner)])
        occ.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.175 * s)
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.175 * s)
    elif geometry in ("l_shape", "l_shape_asym"):
        h = 0.135 * s
        corners = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
        if geometry == "l_shape_asym":  # unequal arms, so the boundary node count can be odd
            corners = [(0, 0), (2.3, 0), (2.3, 0.9), (0.9, 0.9), (0.9, 2), (0, 2)]
        p = [geo.addPoint(x, y, 0, h) for x, y in corners]
        lines = [geo.addLine(p[i], p[(i + 1) % len(p)]) for i in range(len(p))]
        geo.addPlaneSurface([geo.addCurveLoop(lines)])
        geo.synchronize()
    elif geometry == "graded_square":
        fine, coarse = 0.006 * s, 0.09 * s
        p = [geo.addPoint(x, y, 0, coarse) for x, y in [(0, 0), (1, 0), (1, 1), (0, 1)]]
        lines = [geo.addLine(p[i], p[(i + 1) % 4]) for i in range(4)]
        geo.addPlaneSurface([geo.addCurveLoop(lines)])
        geo.synchronize()
        distance = gmsh.model.mesh.field.add("Distance")
        gmsh.model.mesh.field.setNumbers(distance, "PointsList", [p[0]])
        graded_by_distance(gmsh, distance, fine, coarse, 0.0, 1.0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    elif geometry == "airfoil":
        h_box, h_air = 0.25 * s, 0.025 * s
        box = [geo.addPoint(x, y, 0, h_box) for x, y in [(-1.5, -1.5), (3.5, -1.5), (3.5, 1.5), (-1.5, 1.5)]]
        box_loop = geo.addCurveLoop([geo.addLine(box[i], box[(i + 1) % 4]) for i in range(4)])
        foil = [geo.addPoint(x, y, 0, h_air) for x, y in naca0012(60)]
        foil_loop = geo.addCurveLoop([geo.addLine(foil[i], foil[(i + 1) % len(foil)]) for i in range(len(foil))])
        geo.addPlaneSurface([box_loop, foil_loop])
        geo.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 1)
    else:
        raise ValueError(f"unknown geometry {geometry}")
    surfaces = [tag for _, tag in gmsh.model.getEntities(2)]
    gmsh.model.addPhysicalGroup(2, surfaces, 1)
    gmsh.model.setPhysicalName(2, 1, "domain")
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)


def triangle_count(gmsh):
    types, tags, _ = gmsh.model.mesh.getElements(2)
    counts = {gmsh.model.mesh.getElementProperties(t)[0]: len(g) for t, g in zip(types, tags)}
    if set(counts) - {"Triangle 3"}:
        raise RuntimeError(f"gmsh made other elements than triangles: {counts}")
    return counts.get("Triangle 3", 0)


def child_generate(name, target, out):
    """Meshes MESHES[name] near `target` triangles (of the wanted parity) and writes out (+ out.json)."""
    geometry, algorithm, parity = MESHES[name]

    def mesh_at(s, dim):
        gmsh = gmsh_start(name)
        gmsh.option.setNumber("Mesh.Algorithm", algorithm)
        build_geometry(gmsh, geometry, s)
        gmsh.model.mesh.generate(dim)
        return gmsh

    s = 1.0
    for step in range(2):  # count ~ s^-2: guess from the base size, then once more from a mesh of at most 20k
        if step == 1 and target <= 20000:
            break
        trial = s if step == 0 else s * math.sqrt(target / 20000)
        gmsh = mesh_at(trial, 2)
        count = triangle_count(gmsh)
        gmsh.finalize()
        s = trial * math.sqrt(count / target)
    tries = []
    for _ in range(40):  # triangles ≡ boundary nodes (mod 2) for any triangulation: nudge the 1D mesh only
        gmsh = mesh_at(s, 1)
        boundary_nodes = len(gmsh.model.mesh.getNodes()[0])
        tries.append((s, boundary_nodes))
        if boundary_nodes % 2 == parity:
            break
        gmsh.finalize()
        s *= 1.002
    else:
        raise RuntimeError(f"{name}: no boundary node count of parity {parity} near scale {s}: (scale, nodes) {tries[-5:]}")
    gmsh.model.mesh.generate(2)
    tris = triangle_count(gmsh)
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xs, ys = coords[0::3], coords[1::3]
    gmsh.write(out)
    gmsh.finalize()
    info = {"name": name, "geometry": geometry, "algorithm": algorithm, "target": target, "scale": s,
            "triangles": tris, "vertices": len(tags), "boundary_nodes": tries[-1][1],
            "bbox": [min(xs), min(ys), max(xs), max(ys)]}
    with open(out + ".json", "w") as f:
        json.dump(info, f, indent=1)


def child_quadmesh(name, scale, out):
    """gmsh's own quad pipeline on MESHES[name]'s geometry at the size `scale` of its triangle mesh: Mesh.Algorithm 8
    (Frontal-Delaunay for quads) with blossom recombination; writes out (+ out.json with the time of generate(2))."""
    geometry = MESHES[name][0]
    gmsh = gmsh_start(name)
    gmsh.option.setNumber("Mesh.Algorithm", 8)
    gmsh.option.setNumber("Mesh.RecombineAll", 1)
    gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)
    gmsh.option.setNumber("Mesh.CrossFieldClosestPoint", 0)  # gmsh 4.8 crashes in algorithm 8 without it
    build_geometry(gmsh, geometry, scale)
    t0 = time.perf_counter()
    gmsh.model.mesh.generate(2)
    ms = (time.perf_counter() - t0) * 1000.0
    types, etags, _ = gmsh.model.mesh.getElements(2)
    counts = {gmsh.model.mesh.getElementProperties(t)[0]: len(g) for t, g in zip(types, etags)}
    tags, coords, _ = gmsh.model.mesh.getNodes()
    gmsh.write(out)
    gmsh.finalize()
    info = {"ms": ms, "scale": scale, "quads": counts.get("Quadrilateral 4", 0), "triangles": counts.get("Triangle 3", 0),
            "vertices": len(tags)}
    with open(out + ".json", "w") as f:
        json.dump(info, f, indent=1)


def child_recombine(src, algorithm, out):
    """gmsh's recombination of the triangles in src: time of recombine(), vertex check, out (+ out.json)."""
    import gmsh
    gmsh.initialize(["quality"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", 1)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 0)
    gmsh.option.setNumber("Mesh.SaveAll", 0)
    gmsh.open(src)
    tris_in = triangle_count(gmsh)
    tags0, coords0, _ = gmsh.model.mesh.getNodes()
    before = dict(zip(tags0.tolist(), zip(coords0[0::3].tolist(), coords0[1::3].tolist(), coords0[2::3].tolist())))
    gmsh.option.setNumber("Mesh.RecombinationAlgorithm", algorithm)
    # The default (5 passes) merges and moves vertices after recombining; 0 keeps the input's vertices.
    gmsh.option.setNumber("Mesh.RecombineOptimizeTopology", GMSH_TOPOLOGY_PASSES)
    gmsh.logger.start()
    t0 = time.perf_counter()
    gmsh.model.mesh.recombine()
    ms = (time.perf_counter() - t0) * 1000.0
    log = gmsh.logger.get()
    gmsh.logger.stop()
    tags1, coords1, _ = gmsh.model.mesh.getNodes()
    after = dict(zip(tags1.tolist(), zip(coords1[0::3].tolist(), coords1[1::3].tolist(), coords1[2::3].tolist())))
    moved = sum(1 for t, c in before.items() if t in after and after[t] != c)
    types, etags, _ = gmsh.model.mesh.getElements(2)
    counts = {gmsh.model.mesh.getElementProperties(t)[0]: len(g) for t, g in zip(types, etags)}
    quads, tris = counts.get("Quadrilateral 4", 0), counts.get("Triangle 3", 0)
    gmsh.write(out)
    gmsh.finalize()
    notes = [line for line in log if "lossom" in line or "ecombin" in line]
    info = {"algorithm": algorithm, "ms": ms, "vertices_before": len(before), "vertices_after": len(after),
            "vertices_moved": moved, "same_vertices": len(before) == len(after) and moved == 0
            and set(before) == set(after), "triangles_in": tris_in, "quads": quads, "triangles": tris,
            "triangles_conserved": 2 * quads + tris == tris_in,
            "blossom_refused": any("Cannot apply Blossom" in line for line in log), "log": notes[:20]}
    with open(out + ".json", "w") as f:
        json.dump(info, f, indent=1)


# ---------------------------------------------------------------------------------------------- the parent

class Failure(Exception):
    pass


def run(cmd, timeout, what):
    """Runs cmd; returns its CompletedProcess; raises Failure with the command and its output if it fails."""
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise Failure(f"{what}: timed out after {timeout:.0f} s: {shlex.join(cmd)}")
    if p.returncode != 0:
        tail = (p.stderr.strip() or p.stdout.strip())[-800:]
        raise Failure(f"{what}: exit {p.returncode}: {shlex.join(cmd)}\n{tail}")
    p.wall = time.perf_counter() - t0
    return p


class Server:
    """quadify-server on 127.0.0.1:0; the port is read from its first line of stdout."""

    def __init__(self, binary, log_path):
        self.binary, self.log_path, self.starts = binary, log_path, 0
        self.start()

    def restart(self):
        self.stop()
        self.start()

    def start(self):
        binary, log_path = self.binary, self.log_path
        self.starts += 1
        self.log = open(log_path, "a")
        self.proc = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--threads", "1",
                                      "--max-message-mb", "2047", "--log-level", "info"],
                                     stdout=subprocess.PIPE, stderr=self.log, text=True)
        lines = queue.Queue()
        threading.Thread(target=lambda: [lines.put(l) for l in self.proc.stdout], daemon=True).start()
        try:
            line = lines.get(timeout=20)
        except queue.Empty:
            self.stop()
            raise Failure(f"quadify-server printed no port within 20 s (log: {log_path})")
        m = re.search(r"listening on port (\d+)", line)
        if not m:
            self.stop()
            raise Failure(f"quadify-server: unexpected first line {line!r} (log: {log_path})")
        self.address = f"127.0.0.1:{m.group(1)}"

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()


def read_json(path):
    with open(path) as f:
        return json.load(f)


def metrics(quadify, mesh, spec, out_json, timeout):
    run([quadify, "metrics", mesh, "--field", spec, "--metrics-json", out_json], timeout, f"metrics {mesh}")
    return read_json(out_json)


def row(method, field, smoothed, m, tris_in, ms, note=""):
    return {"method": method, "field": field, "smoothed": smoothed, "quads": m["quads"],
            "triangles": m["triangles"], "left_pct": 100.0 * m["triangles"] / tris_in, "e_g": m["e_g"],
            "e_d": m["e_d"], "e_t": m["e_t"], "min_sj": m["min_scaled_jacobian"],
            "inverted": m["inverted_elements"], "ms": ms, "note": note}


def generate(args, name, size):
    path = os.path.join(args.work, "meshes", f"{name}_{size_label(size)}.msh")
    if not (os.path.exists(path) and os.path.exists(path + ".json")):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        t0 = time.perf_counter()
        run([sys.executable, os.path.abspath(__file__), "_generate", name, str(size), path], args.gmsh_timeout,
            f"gmsh meshing {name} at {size_label(size)}")
        log(f"  generated {path} in {time.perf_counter() - t0:.1f} s")
    return path, read_json(path + ".json")


def recombine(args, mesh_path, algorithm):
    out = mesh_path[:-4] + f"_gmsh{'blossom' if algorithm else 'simple'}.msh"
    if args.fresh_gmsh or not (os.path.exists(out) and os.path.exists(out + ".json")):
        run([sys.executable, os.path.abspath(__file__), "_recombine", mesh_path, str(algorithm), out],
            args.gmsh_timeout, f"gmsh recombine (algorithm {algorithm}) {mesh_path}")
    return out, read_json(out + ".json")


def quadmesh(args, name, info, mesh_path):
    out = mesh_path[:-4] + "_gmshalg8.msh"
    if args.fresh_gmsh or not (os.path.exists(out) and os.path.exists(out + ".json")):
        run([sys.executable, os.path.abspath(__file__), "_quadmesh", name, repr(info["scale"]), out],
            args.gmsh_timeout, f"gmsh algorithm 8 + blossom on {name}'s geometry")
    return out, read_json(out + ".json")


def boundary_edges(triangles):
    """The (smaller, larger) vertex pairs of the edges that one triangle uses, as an (E, 2) array."""
    import numpy as np
    t = np.asarray(triangles, dtype=np.int64)
    e = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    pairs, counts = np.unique(e, axis=0, return_counts=True)
    return pairs[counts == 1]


def kept_check(input_path, retriangulated_path, method):
    """What the retriangulation kept of the input, checked on the files: flip — the very same vertices (coordinates
    exactly, in order) and triangle count; remesh — the input's boundary vertices, exactly and in order, as the first
    vertices; both — every boundary edge, compared by its two points' coordinates."""
    import meshio
    import numpy as np
    a, b = meshio.read(input_path), meshio.read(retriangulated_path)
    pa, pb = a.points[:, :2], b.points[:, :2]
    ta, tb = a.cells_dict["triangle"], b.cells_dict["triangle"]
    ea, eb = boundary_edges(ta), boundary_edges(tb)

    def by_coordinates(points, edges):
        return {frozenset((tuple(points[i]), tuple(points[j]))) for i, j in edges}

    boundary = np.unique(ea)
    if method == "flip":
        vertices = pa.shape == pb.shape and bool(np.array_equal(pa, pb)) and len(ta) == len(tb)
    else:
        vertices = len(pb) >= len(boundary) and bool(np.array_equal(pa[boundary], pb[:len(boundary)]))
    return {"vertices": vertices, "boundary_edges": by_coordinates(pa, ea) == by_coordinates(pb, eb),
            "input_boundary_edges": int(len(ea)), "triangles": int(len(tb)), "vertices_out": int(len(pb))}


def log(msg):
    print(msg, flush=True)


def convert_row(args, quadify, server, label, path, stem, spec, method, flags, smooth, tris_in, skipped, time_twice,
                kept_of=None):
    """One quadify conversion of `path` (flags, smoothing) and `quadify metrics` of its output: the row, or None
    when it failed (said in `skipped`). time_twice: convert again and keep the faster time. kept_of: the input, to
    check what the retriangulation kept of it (unsmoothed rows; the row's "kept")."""
    fname = spec.split(":")[0]
    convert_timeout = args.convert_timeout * max(1.0, tris_in / 100000)
    out = stem + f"_{method.replace(' ', '_')}_{fname}_s{smooth}.msh"
    cj, mj = out[:-4] + "_convert.json", out[:-4] + "_metrics.json"
    retriangulated = out[:-4] + "_retriangulated.msh" if kept_of and smooth == 0 else None
    extra = (SMOOTHED_EXTRA.get(method, []) if smooth else []) + (
        ["--write-retriangulated", retriangulated] if retriangulated else [])
    cmd = [quadify, "convert", path, "-o", out, "--server", server.address, "--field", spec,
           "--weight", "0.5"] + flags + ["--smooth", str(smooth), "--metrics-json", cj,
           "--timeout", f"{convert_timeout:.0f}"] + (args.smoothing_flag if smooth else []) + extra
    kept = None
    try:
        for attempt in (1, 2):  # once more if the server had gone (crashed, or stopped from outside)
            try:
                run(cmd[:cmd.index("--server") + 1] + [server.address] + cmd[cmd.index("--server") + 2:],
                    convert_timeout + 30, f"{label} convert")
                break
            except Failure as e:
                if server.proc.poll() is None or attempt == 2:
                    raise
                note = (f"{label} {fname}: {method} smooth {smooth}: quadify-server exited with status "
                        f"{server.proc.returncode} during the request (see {server.log_path}); "
                        f"restarted and retried. The first attempt: {e}")
                skipped.append(note)
                log(f"  RETRY {note}")
                server.restart()
        conv = read_json(cj)
        m = metrics(quadify, out, spec, mj, args.metrics_timeout * max(1.0, tris_in / 100000))
        if retriangulated:
            kept = kept_check(kept_of, retriangulated, method)
    except Failure as e:
        msg = f"{label} {fname}: {method} smooth {smooth} failed: {e}"
        if server.proc.poll() is not None:
            msg += (f"\n  quadify-server exited with status {server.proc.returncode} "
                    f"(log {server.log_path}); restarted")
            server.restart()
        skipped.append(msg)
        log(f"  FAILED {msg}")
        return None
    finally:
        for f in (out, retriangulated):
            if f and tris_in > args.keep_max and os.path.exists(f):
                os.remove(f)
    if (m["quads"], m["triangles"]) != (conv["quads"], conv["triangles"]):
        skipped.append(f"{label} {fname} {method}: convert reported {conv['quads']} quads "
                       f"{conv['triangles']} triangles, metrics of the file {m['quads']}/{m['triangles']}")
    ms = conv["timings_ms"]["total"]
    if time_twice:
        # The time targets at 1M are judged on these: a second conversion, the faster kept, so that one slow run on
        # this shared VM does not decide it.
        again, again_json = out[:-4] + "_again.msh", cj[:-5] + "_again.json"
        try:
            cmd2 = [again if a == out else again_json if a == cj else a for a in cmd]
            if retriangulated:
                del cmd2[cmd2.index("--write-retriangulated"):cmd2.index("--write-retriangulated") + 2]
            cmd2[cmd2.index("--server") + 1] = server.address
            run(cmd2, convert_timeout + 30, f"{label} convert again")
            ms = min(ms, read_json(again_json)["timings_ms"]["total"])
        except Failure as e:
            skipped.append(f"{label} {fname}: {method} smooth {smooth}: the timing rerun failed: {e}")
        finally:
            if os.path.exists(again):
                os.remove(again)
    r = row(method, spec, smooth > 0, m, tris_in, ms)
    if kept is not None:
        r["kept"] = kept
    if "retriangulate" in conv:
        r["retriangulate"] = conv["retriangulate"]
        r["retriangulate_ms"] = conv["timings_ms"].get("retriangulate", 0.0)
    return r


def measure_mesh(args, quadify, server, name, size, skipped):
    path, info = generate(args, name, size)
    tris_in = info["triangles"]
    x0, y0, x1, y1 = info["bbox"]
    fields = ["uniform:30", f"circular:{(x0 + x1) / 2:g},{(y0 + y1) / 2:g}", "boundary"]
    out_dir = os.path.join(args.work, "out")
    os.makedirs(out_dir, exist_ok=True)
    stem = os.path.join(out_dir, os.path.basename(path)[:-4])
    rows, gmsh_info = [], {}
    label = f"{name} {size_label(size)}"
    quad_info = None
    for alg, method, limit in [(0, "gmsh simple", args.simple_max), (1, "gmsh blossom", args.blossom_max)]:
        if size > limit:
            skipped.append(f"{label}: {method} not run (nominal size above {size_label(limit)})")
            continue
        try:
            out, ginfo = recombine(args, path, alg)
        except Failure as e:
            skipped.append(f"{label}: {method} failed: {e}")
            continue
        gmsh_info[method] = ginfo
        note = "gmsh refused blossom (odd), fell back to simple" if ginfo["blossom_refused"] and alg == 1 else ""
        for spec in fields:
            m = metrics(quadify, out, spec, stem + f"_{method.split()[1]}_{spec.split(':')[0]}.json",
                        args.metrics_timeout * max(1.0, tris_in / 100000))
            rows.append(row(method, spec, False, m, tris_in, ginfo["ms"], note))
        log(f"  {label}: {method} {ginfo['ms']:.0f} ms")
    for spec in fields:
        fname = spec.split(":")[0]
        for pairing in PAIRINGS:
            if pairing == "optimal" and size > args.optimal_max:
                if spec == fields[0]:
                    skipped.append(f"{label}: optimal not run (nominal size above --optimal-max "
                                   f"{size_label(args.optimal_max)}; see the note above)")
                continue
            for smooth in (0,) if pairing == "repair inf" else (0, SMOOTH):
                r = convert_row(args, quadify, server, label, path, stem, spec, pairing, PAIRING_FLAGS[pairing],
                                smooth, tris_in, skipped, size >= args.time_twice_from and pairing in ("greedy", "repair"))
                if r:
                    rows.append(r)
        for method, flags in RETRIANGULATIONS.items():
            if method not in args.retriangulations:
                continue
            for smooth in (0, SMOOTH):
                r = convert_row(args, quadify, server, label, path, stem, spec, method, flags, smooth, tris_in,
                                skipped, size >= args.time_twice_from and not smooth, kept_of=path)
                if r:
                    rows.append(r)
        log(f"  {label}: {spec} done")
    if "remesh" in args.retriangulations and size <= args.quadmesh_max:
        try:
            out, qinfo = quadmesh(args, name, info, path)
            for spec in fields:
                m = metrics(quadify, out, spec, stem + f"_gmshalg8_{spec.split(':')[0]}.json",
                            args.metrics_timeout * max(1.0, tris_in / 100000))
                rows.append(row(GMSH_QUAD, spec, False, m, 2 * qinfo["quads"] + qinfo["triangles"], qinfo["ms"]))
            quad_info = qinfo
            log(f"  {label}: {GMSH_QUAD} {qinfo['ms']:.0f} ms, {qinfo['quads']} quads")
        except Failure as e:
            skipped.append(f"{label}: {GMSH_QUAD} failed: {e}")
    elif "remesh" in args.retriangulations:
        skipped.append(f"{label}: {GMSH_QUAD} not run (nominal size above --quadmesh-max "
                       f"{size_label(args.quadmesh_max)})")
    return {"name": name, "size": size, "path": path, "info": info, "fields": fields, "rows": rows,
            "gmsh": gmsh_info, "gmsh_quad": quad_info}


# ---------------------------------------------------------------------------------------------- the report

def fmt(x, digits=4):
    return f"{x:.{digits}f}"


def find(rows, method, field, smoothed=False):
    for r in rows:
        if r["method"] == method and r["field"] == field and r["smoothed"] == smoothed:
            return r
    return None


def verdict(ok):
    return "PASS" if ok else "FAIL"


# Ceiling pairs bench/target_bound tests, by key: e_g ≤ 1.05 × blossom's always; e_d ≤ the text's, computed by
# BOUND_CEILINGS from the blossom and greedy rows.
BOUND_QUESTIONS = {"greedy": "1.10 × greedy's (repair's two targets)",
                   "blossom": "0.75 × blossom's (repair's e_g target and the 25 % e_d target)"}
BOUND_CEILINGS = {"greedy": lambda b, g: 1.10 * g["e_d"], "blossom": lambda b, g: 0.75 * b["e_d"]}


def bound_lines(results, key):
    """The lines and verdicts of one BOUND_QUESTIONS entry, one line per mesh."""
    lines, oks, checks = [], [], []
    for res in results:
        label = f"{res['name']} {size_label(res['size'])}"
        parts = []
        for spec, bound in sorted(res.get("bounds", {}).get(key, {}).items()):
            name = spec.split(":")[0]
            if "self_check" in bound:
                checks.append(bound["self_check"])
            if bound.get("self_check", 0) > 1e-6:
                parts.append(f"{name}: BOUND FAILED ITS SELF-CHECK (it excludes repair's own figures, bound "
                             f"{bound['self_check']:.3g}); not counted")
                continue
            reachable, wit = not bound["unreachable"], bound.get("witness")
            oks.append(reachable)
            if reachable and wit:
                parts.append(f"{name}: reachable — the relaxation found a pairing with {wit['quads']} quads (≥ "
                             f"{bound['min_quads']:.0f}), mean e_g {fmt(wit['mean_e_g'])} ≤ {fmt(bound['max_e_g'])}, "
                             f"mean e_d {fmt(wit['mean_e_d'])} ≤ {fmt(bound['max_e_d'])}")
            elif reachable:
                parts.append(f"{name}: not decided (best bound {bound['bound']:.3g} ≤ 0, no pairing found that meets "
                             f"both)")
            else:
                parts.append(f"{name}: unreachable — every pairing with ≥ {bound['min_quads']:.0f} quads has "
                             f"Σ λ·(e_g − {fmt(bound['max_e_g'])}) + (1 − λ)·(e_d − {fmt(bound['max_e_d'])}) ≥ "
                             f"{bound['bound']:.3g} > 0 at λ = {bound['lambda']:.1f}")
        if parts:
            lines.append(f"- {label}: " + "; ".join(parts))
    if checks:
        lines.append(f"- Self-check: {sum(c <= 1e-6 for c in checks)} of {len(checks)} bounds with repair's own "
                     f"figures as the ceilings are ≤ 0, as they must be (highest {max(checks):.3g})")
    return lines, oks


def per_field(results, methods, judge):
    """One line per mesh: judge(res, spec, *rows) → (ok, text) for each field with an unsmoothed row of every
    method (ok None: not judged, n/a); the mesh passes if every judged field does."""
    lines, oks = [], []
    for res in results:
        parts, mesh_ok, judged = [], True, False
        for spec in res["fields"]:
            rows = [find(res["rows"], m, spec) for m in methods]
            if not all(rows):
                continue
            ok, text = judge(res, spec, *rows)
            judged |= ok is not None
            mesh_ok &= ok is not False
            parts.append(text + (" ✗" if ok is False else ""))
        if parts and not judged:  # every field n/a (the judge's None)
            lines.append(f"- {res['name']} {size_label(res['size'])}: n/a — " + "; ".join(parts))
        elif parts:
            oks.append(mesh_ok)
            lines.append(f"- {res['name']} {size_label(res['size'])}: {verdict(mesh_ok)} — " + "; ".join(parts))
    return lines, oks


def time_at_1m(results, method, base, factor, smoothings, extra=lambda row: ""):
    """Per 1M mesh: `method`'s time at most `factor` × `base`'s, each field and smoothing (lines, oks)."""
    lines, oks = [], []
    for res in results:
        if res["size"] < 1000000:
            continue
        parts, mesh_ok = [], True
        for spec in res["fields"]:
            for sm in smoothings:
                a, b = find(res["rows"], method, spec, sm), find(res["rows"], base, spec, sm)
                if not (a and b):
                    continue
                ok = a["ms"] <= factor * b["ms"]
                mesh_ok &= ok
                parts.append(f"{spec.split(':')[0]}{'/s' if sm else ''} {a['ms']:.0f} vs {b['ms']:.0f} ms "
                             f"(×{a['ms'] / b['ms']:.2f}{extra(a)}){'' if ok else ' ✗'}")
        if parts:
            oks.append(mesh_ok)
            lines.append(f"- {res['name']} {size_label(res['size'])}: {verdict(mesh_ok)} — " + "; ".join(parts))
    return lines or ["- n/a: no mesh of 1M triangles in this run"], oks


def evaluate(results):
    """The targets of issue 4: a list of (title, [lines]) with PASS/FAIL and the figures."""
    sections = []

    def add(title, lines, oks):
        sections.append((title, lines, oks))

    # 1a/1b repair leftovers
    lines, oks = [], []
    for res in results:
        label, tris_in = f"{res['name']} {size_label(res['size'])}", res["info"]["triangles"]
        rep = [r for r in res["rows"] if r["method"] == "repair"]
        if not rep:
            lines.append(f"- {label}: n/a (repair not run)")
            continue
        worst = max(rep, key=lambda r: r["triangles"])
        allowed = tris_in % 2  # single region
        ok_pct = worst["left_pct"] <= 0.5
        ok_one = worst["triangles"] <= allowed
        oks.append(ok_pct and ok_one)
        floor = ""
        if "max_pairs" in res:
            least = tris_in - 2 * res["max_pairs"]
            floor = f"; no pairing can leave fewer than {least}" if least else "; a pairing with none left exists"
        lines.append(f"- {label} ({tris_in} triangles, {'odd' if allowed else 'even'}): ≤ 0.5 % "
                     f"{verdict(ok_pct)}, ≤ {allowed} left {verdict(ok_one)} — worst {worst['triangles']} left "
                     f"({fmt(worst['left_pct'], 3)} %, {worst['field']}, {'smoothed' if worst['smoothed'] else 'unsmoothed'})"
                     f"{floor}")
    if any("max_pairs" in res for res in results):
        lines.append("")
        lines.append("\"No pairing can leave fewer\": the candidate graph's maximum matching (`bench/target_bound "
                     "MESH SPEC --max-pairs`, LEMON with unit weights) has k pairs, so every pairing leaves at least "
                     "T − 2k triangles; where that is above the allowance, the stricter reading cannot be met by any "
                     "pairing. Repair with `--repair-max-cost inf` reaches k too (tests/core), at a cost in e_d and "
                     "time: on plate_hole_frontal 1M, 0 left instead of 0.17 %, e_d 0.283 instead of 0.210, pairing "
                     "5.0 s instead of 0.18 s (`bench/pairing_probe`, unrecorded core settings; see the note on "
                     "issue 4).")
    add("Repair leaves at most 0.5 % triangles, at most one per odd region (every field, smoothed and not)", lines, oks)

    # 1b': repair without bound or budget: the stricter reading of 1a where a pairing can meet it, and its price
    def against_floor(res, spec, u, r):
        floor = res["info"]["triangles"] - 2 * res["max_pairs"] if "max_pairs" in res else None
        ok = floor is None or u["triangles"] == floor
        return ok, (f"{spec.split(':')[0]} {u['triangles']} left{'' if floor is None else f' (floor {floor})'}, "
                    f"e_d {fmt(u['e_d'])} vs {fmt(r['e_d'])} (×{u['e_d'] / r['e_d']:.2f}), "
                    f"{u['ms']:.0f} vs {r['ms']:.0f} ms")

    lines, oks = per_field(results, ("repair inf", "repair"), against_floor)
    lines.append("")
    lines.append("`--repair-max-cost inf` lifts the cost bound and the search budgets: it leaves only what no pairing "
                 "can avoid (PASS: exactly the floor of `target_bound --max-pairs`, where it was computed), at the "
                 "price in alignment and time shown against the default repair (unsmoothed).")
    add("Not an issue target: repair with no bound (`--repair-max-cost inf`) against the floor and against the "
        "default repair", lines, oks)

    # 1c repair e_d vs greedy
    lines, oks = [], []
    for res in results:
        label = f"{res['name']} {size_label(res['size'])}"
        parts, mesh_ok = [], True
        for spec in res["fields"]:
            for sm in (False, True):
                g, r = find(res["rows"], "greedy", spec, sm), find(res["rows"], "repair", spec, sm)
                if not (g and r):
                    continue
                if any((label, x["method"], spec, sm) in SUSPECT for x in (g, r)):
                    parts.append(f"{spec.split(':')[0]}{'/s' if sm else ''} not evaluated (quadify metrics gave "
                                 f"e_d 0, convert did not; see Convert and metrics disagree)")
                    continue
                ok = r["e_d"] <= 1.10 * g["e_d"] + 1e-12
                mesh_ok &= ok
                ratio = r["e_d"] / g["e_d"] if g["e_d"] > 0 else float("inf") if r["e_d"] > 0 else 1.0
                parts.append(f"{spec.split(':')[0]}{'/s' if sm else ''} {fmt(r['e_d'])} vs {fmt(g['e_d'])} "
                             f"(×{ratio:.3f}){'' if ok else ' ✗'}")
        if parts:
            oks.append(mesh_ok)
            lines.append(f"- {label}: {verdict(mesh_ok)} — " + "; ".join(parts))
    add("Repair's mean e_d at most 10 % above greedy's (same field and smoothing; /s = smoothed)", lines, oks)

    # 1d repair e_g vs blossom
    lines, oks = [], []
    for res in results:
        label = f"{res['name']} {size_label(res['size'])}"
        parts, mesh_ok, na = [], True, None
        for spec in res["fields"]:
            b, r = find(res["rows"], "gmsh blossom", spec), find(res["rows"], "repair", spec)
            if not b:
                na = "gmsh blossom not run"
                break
            if b["note"]:
                na = b["note"]
                break
            if not r:
                continue
            ok = r["e_g"] <= 1.05 * b["e_g"]
            mesh_ok &= ok
            parts.append(f"{spec.split(':')[0]} {fmt(r['e_g'])} vs {fmt(b['e_g'])} (×{r['e_g'] / b['e_g']:.3f})"
                         f"{'' if ok else ' ✗'}")
        if na:
            lines.append(f"- {label}: n/a ({na})")
        elif parts:
            oks.append(mesh_ok)
            lines.append(f"- {label}: {verdict(mesh_ok)} — " + "; ".join(parts))
    add("Repair's mean e_g at most 5 % above gmsh blossom's on the same input (unsmoothed, a = 0.5)", lines, oks)

    # 1e: can any pairing that leaves at most 0.5 % triangles meet 1d together with 1c, or with the e_d target
    # against blossom? bench/target_bound's Lagrangian bound (see its header) answers "no" with a proof where it is
    # positive. Fields whose e_d `quadify metrics` computes as the conversion scored it: the analytic ones.
    for key, d_text in BOUND_QUESTIONS.items():
        lines, oks = bound_lines(results, key)
        lines.append("")
        lines.append("How to read it: a pairing is a matching of the candidate graph (only strictly convex pairs "
                     "within a region can be quads). If one had at least m quads (at most 0.5 % triangles left) with "
                     f"mean e_g ≤ G (1.05 × blossom's) and mean e_d ≤ D ({d_text}), then Σ over its quads of "
                     "λ·(e_g − G) + (1 − λ)·(e_d − D) would be ≤ 0 for every λ in [0, 1]. `bench/target_bound` "
                     "bounds that sum from below over all such pairings by Lagrangian relaxation (a price μ per quad; "
                     "LEMON's weighted blossom solves each relaxed problem exactly), so a positive bound proves the "
                     "two targets cannot hold together on that mesh and field, whatever the pairing algorithm. Each "
                     "relaxed problem's solution is itself a pairing; where one has enough quads and meets both "
                     "ceilings it is shown as proof of the opposite (reachable). As a self-check the script also "
                     "bounds with repair's own means and quad count as the ceilings, which a real pairing meets and "
                     "so must never be excluded. The bound says nothing of smoothed meshes (smoothing moves the "
                     "vertices), nor of methods that are not pairings.")
        add(f"Could any pairing that leaves at most 0.5 % triangles have mean e_g ≤ 1.05 × blossom's and mean e_d ≤ "
            f"{d_text} together? (PASS: not excluded by bench/target_bound)", lines, oks)

    # 1f: repair against the optimum it approximates: optimal minimises the same total score among the pairings
    # with the most quads.
    def against_optimal(res, spec, r, o):
        ratio = (r["e_g"] + r["e_d"]) / (o["e_g"] + o["e_d"])
        return ratio <= 1.05, (f"{spec.split(':')[0]} {fmt(0.5 * (r['e_g'] + r['e_d']))} vs "
                               f"{fmt(0.5 * (o['e_g'] + o['e_d']))} (×{ratio:.3f}; repair {r['quads']} quads, "
                               f"optimal {o['quads']})")

    lines, oks = per_field(results, ("repair", "optimal"), against_optimal)
    add("Not an issue target: repair's mean e = 0.5·(e_g + e_d) within 5 % of optimal's (unsmoothed)", lines, oks)

    # 2 optimal on even meshes
    lines, oks = [], []
    for res in results:
        label, tris_in = f"{res['name']} {size_label(res['size'])}", res["info"]["triangles"]
        opt = [r for r in res["rows"] if r["method"] == "optimal"]
        if not opt:
            lines.append(f"- {label}: n/a (optimal not run)")
            continue
        worst = max(r["triangles"] for r in opt)
        if tris_in % 2:
            lines.append(f"- {label}: n/a (odd region, {tris_in} triangles); optimal left at most {worst}")
            continue
        oks.append(worst == 0)
        b = [r for r in res["rows"] if r["method"] == "gmsh blossom"]
        extra = f"; gmsh blossom left {b[0]['triangles']}" if b else ""
        if "max_pairs" in res:
            least = tris_in - 2 * res["max_pairs"]
            extra += (f"; the candidate graph's maximum matching leaves {least}"
                      f"{', so no pairing can leave none' if least else ''}")
        lines.append(f"- {label}: {verdict(worst == 0)} — at most {worst} left over {len(opt)} runs{extra}")
    add("Optimal leaves no triangle in a region with an even triangle count", lines, oks)

    # 3 scaled Jacobian
    lines, oks = [], []
    for res in results:
        label = f"{res['name']} {size_label(res['size'])}"
        ours = [r for r in res["rows"] if not r["method"].startswith("gmsh")]
        theirs = [r for r in res["rows"] if r["method"].startswith("gmsh")]
        if not ours:
            continue
        worst = min(ours, key=lambda r: r["min_sj"])
        ok = worst["min_sj"] > 0 and all(r["inverted"] == 0 for r in ours)
        oks.append(ok)
        extra = f"; gmsh's lowest {fmt(min(r['min_sj'] for r in theirs))}" if theirs else ""
        lines.append(f"- {label}: {verdict(ok)} — lowest {fmt(worst['min_sj'])} ({worst['method']}, "
                     f"{worst['field'].split(':')[0]}, {'smoothed' if worst['smoothed'] else 'unsmoothed'}){extra}")
    add("No element with scaled Jacobian ≤ 0 in any quadify output, smoothed or not", lines, oks)

    # 4 e_d vs blossom
    lines, oks = [], []
    for res in results:
        label = f"{res['name']} {size_label(res['size'])}"
        parts, mesh_ok, na = [], True, None
        for spec in res["fields"]:
            b = find(res["rows"], "gmsh blossom", spec)
            if not b or b["note"]:
                na = b["note"] if b else "gmsh blossom not run"
                break
            for pairing in PAIRINGS:
                r = find(res["rows"], pairing, spec)
                if not r or pairing == "repair inf":
                    continue
                ok = r["e_d"] <= 0.75 * b["e_d"]
                mesh_ok &= ok
                parts.append(f"{spec.split(':')[0]} {pairing} {fmt(r['e_d'])} vs {fmt(b['e_d'])} "
                             f"({100 * (1 - r['e_d'] / b['e_d']):.0f} % below){'' if ok else ' ✗'}")
        if na:
            lines.append(f"- {label}: n/a ({na})")
        elif parts:
            oks.append(mesh_ok)
            lines.append(f"- {label}: {verdict(mesh_ok)} — " + "; ".join(parts))
    add("With a field, mean e_d at a = 0.5 at least 25 % below gmsh blossom's (unsmoothed, every pairing)",
        lines, oks)

    # 5a repair time vs greedy at 1M
    lines, oks = time_at_1m(results, "repair", "greedy", 1.5, (False, True))
    if oks:
        lines.append("- Each time is the faster of two conversions through the server (`--time-twice-from`), while the "
                     "machine may be shared (see the date line); `docs/PERFORMANCE.md` has best-of-three runs of the "
                     "core alone on a quiet machine.")
    add("Repair costs at most 1.5 × greedy's time at 1M triangles (timings_ms.total)", lines, oks)

    # 5b repair/optimal ≥ 100× faster than blossom at 100k
    lines, oks = [], []
    for res in results:
        if res["size"] != 100000:
            continue
        label = f"{res['name']} {size_label(res['size'])}"
        b = res["gmsh"].get("gmsh blossom")
        if not b:
            lines.append(f"- {label}: n/a (gmsh blossom not run)")
            continue
        parts, mesh_ok = [], True
        for pairing in ("repair", "optimal"):
            runs = [r for r in res["rows"] if r["method"] == pairing and not r["smoothed"]]
            if not runs:
                mesh_ok = False
                parts.append(f"{pairing} not run ✗")
                continue
            slowest = max(r["ms"] for r in runs)
            ok = b["ms"] >= 100 * slowest
            mesh_ok &= ok
            parts.append(f"{pairing} slowest {slowest:.0f} ms (×{b['ms'] / slowest:.0f} faster){'' if ok else ' ✗'}")
        oks.append(mesh_ok)
        greedy_runs = [r["ms"] for r in res["rows"] if r["method"] == "greedy" and not r["smoothed"]]
        if greedy_runs and b["ms"] < 100 * min(greedy_runs):
            parts.append(f"unreachable here: greedy's whole conversion, which repair starts from and whose "
                         f"validation, field, scoring and metrics every strategy shares, takes {min(greedy_runs):.0f} ms "
                         f"> 1/100 of gmsh blossom's")
        lines.append(f"- {label}: {verdict(mesh_ok)} — gmsh blossom {b['ms']:.0f} ms; " + "; ".join(parts))
    if not lines:
        lines.append("- n/a: no mesh of 100k triangles in this run")
    add("At 100k triangles repair and optimal at least 100 × faster than gmsh blossom (unsmoothed, every field)",
        lines, oks)
    return sections


def evaluate_retriangulation(results):
    """The targets of issue 13 (flip and remesh before repair): a list of (title, [lines], [oks])."""
    sections = []
    rows_of = lambda res, method: [r for r in res["rows"] if r["method"] == method]

    # flip against blossom on the same input and field
    def flip_vs_blossom(res, spec, f, b):
        if b["note"]:
            return None, f"{spec.split(':')[0]} n/a ({b['note']})"
        ok = f["e_d"] <= 0.60 * b["e_d"] and f["e_g"] <= b["e_g"]
        return ok, (f"{spec.split(':')[0]} e_d {fmt(f['e_d'])} vs {fmt(b['e_d'])} "
                    f"({100 * (1 - f['e_d'] / b['e_d']):.0f} % below), e_g {fmt(f['e_g'])} vs {fmt(b['e_g'])}")

    lines, oks = per_field(results, ("flip", "gmsh blossom"), flip_vs_blossom)
    sections.append(("flip + repair: mean e_d at least 40 % below gmsh blossom's and mean e_g no worse than "
                     "blossom's (same input and field, unsmoothed)", lines, oks))

    # flip: leftovers, kept vertices and boundary, no inverted element
    lines, oks = [], []
    for res in results:
        label, runs = f"{res['name']} {size_label(res['size'])}", rows_of(res, "flip")
        if not runs:
            continue
        worst = max(runs, key=lambda r: r["left_pct"])
        kept = [r["kept"] for r in runs if "kept" in r]
        vertices_ok = bool(kept) and all(k["vertices"] and k["boundary_edges"] for k in kept)
        sj_ok = all(r["min_sj"] > 0 and r["inverted"] == 0 for r in runs)
        flips = [r["retriangulate"]["edges_flipped"] for r in runs if "retriangulate" in r and not r["smoothed"]]
        ok = worst["left_pct"] <= 0.5 and vertices_ok and sj_ok
        oks.append(ok)
        lines.append(f"- {label}: {verdict(ok)} — worst {fmt(worst['left_pct'], 3)} % left ({worst['field']}"
                     f"{', smoothed' if worst['smoothed'] else ''}); vertices and {kept[0]['input_boundary_edges'] if kept else '?'} "
                     f"boundary edges unchanged in {sum(k['vertices'] and k['boundary_edges'] for k in kept)} of "
                     f"{len(kept)} checked; lowest scaled Jacobian {fmt(min(r['min_sj'] for r in runs))}"
                     f"{'; ' + ', '.join(map(str, flips)) + ' edges flipped' if flips else ''}")
    sections.append(("flip + repair: at most 0.5 % triangles left, every input vertex and boundary edge unchanged "
                     "(checked on the written triangulation), no scaled Jacobian ≤ 0", lines, oks))

    # flip at 1M within 2x repair's time
    lines, oks = time_at_1m(results, "flip", "repair", 2.0, (False,),
                            lambda f: f"; the flips {f.get('retriangulate_ms', 0):.0f} ms")
    sections.append(("flip + repair at 1M triangles within 2 × repair's time (timings_ms.total, the faster of two)",
                     lines, oks))

    # remesh with the boundary field
    lines, oks = [], []
    for res in results:
        plain, smoothed = find(res["rows"], "remesh", "boundary"), find(res["rows"], "remesh", "boundary", True)
        if not plain:
            continue
        ok = plain["e_g"] <= 0.10 and plain["e_d"] <= 0.06
        text = f"repair e_g {fmt(plain['e_g'])}, e_d {fmt(plain['e_d'])}{'' if ok else ' ✗'}"
        if smoothed:
            ok_s = smoothed["e_g"] <= 0.05 and smoothed["e_d"] <= 0.05
            text += (f"; --all-quad --smooth {SMOOTH}: e_g {fmt(smoothed['e_g'])}, e_d {fmt(smoothed['e_d'])}"
                     f"{'' if ok_s else ' ✗'}")
            ok &= ok_s
        oks.append(ok)
        lines.append(f"- {res['name']} {size_label(res['size'])}: {verdict(ok)} — {text}")
    sections.append(("remesh + repair with the boundary field: mean e_g ≤ 0.10 and e_d ≤ 0.06; with --all-quad "
                     f"--smooth {SMOOTH}, e_g ≤ 0.05 and e_d ≤ 0.05 (the paper's 1B: 0.029, 0.034)", lines, oks))

    # remesh against gmsh's own quad mesher, with user fields that are not the boundary's
    lines, oks, side = [], [], []
    for res in results:
        parts, mesh_ok, judged = [], True, False
        for spec in res["fields"]:
            ours, theirs = find(res["rows"], "remesh", spec), find(res["rows"], GMSH_QUAD, spec)
            if not (ours and theirs):
                continue
            name = spec.split(":")[0]
            text = (f"{name} e_d {fmt(ours['e_d'])} vs {fmt(theirs['e_d'])}, e_g {fmt(ours['e_g'])} vs "
                    f"{fmt(theirs['e_g'])}")
            if spec == "boundary":
                side.append(f"- {res['name']} {size_label(res['size'])}: {text} ({theirs['quads']} quads and "
                            f"{theirs['triangles']} triangles against our {ours['quads']} and {ours['triangles']})")
                continue
            judged = True
            ok = ours["e_d"] <= 0.70 * theirs["e_d"] and ours["e_g"] <= 1.5 * theirs["e_g"]
            mesh_ok &= ok
            parts.append(text + ("" if ok else " ✗"))
        if judged:
            oks.append(mesh_ok)
            lines.append(f"- {res['name']} {size_label(res['size'])}: {verdict(mesh_ok)} — " + "; ".join(parts))
    if side:
        lines += ["", f"With the boundary field, side by side (not a target; gmsh may re-discretize the boundary, we "
                      f"may not):"] + side
    sections.append((f"remesh + repair against {GMSH_QUAD} regenerated from the same geometry, fields uniform:30 and "
                     "circular: mean e_d at least 30 % below its, mean e_g at most 1.5 × its (unsmoothed)", lines, oks))

    # remesh keeps the boundary, and its time at 1M
    lines, oks = [], []
    for res in results:
        runs = rows_of(res, "remesh")
        if not runs:
            continue
        kept = [r["kept"] for r in runs if "kept" in r]
        ok = bool(kept) and all(k["vertices"] and k["boundary_edges"] for k in kept)
        text = (f"boundary vertices and {kept[0]['input_boundary_edges'] if kept else '?'} boundary edges identical "
                f"in {sum(k['vertices'] and k['boundary_edges'] for k in kept)} of {len(kept)} checked")
        if res["size"] >= 1000000:
            slowest = max(r["ms"] for r in runs if not r["smoothed"])
            ok &= slowest <= 3000
            text += (f"; slowest unsmoothed conversion (each the faster of two) {slowest:.0f} ms (≤ 3000)"
                     f"{'' if slowest <= 3000 else ' ✗'}")
        oks.append(ok)
        lines.append(f"- {res['name']} {size_label(res['size'])}: {verdict(ok)} — {text}")
    sections.append(("remesh: the input's boundary vertices (exactly, first) and boundary edges kept; 1M triangles "
                     "in ≤ 3 s", lines, oks))
    return sections


SUSPECT = set()  # (mesh label, method, field, smoothed) whose metrics e_d is 0 while convert's is not


def bound_run(args, cmd, what):
    """target_bound's JSON for cmd and the commit it was computed at: from WORK/bounds when an earlier run computed
    the very same command (same mesh file, field and ceilings; unless --fresh-bounds), else computed now and kept."""
    import hashlib
    key = hashlib.sha1(json.dumps(cmd[1:]).encode()).hexdigest()[:16]
    path = os.path.join(args.work, "bounds", key + ".json")
    if not getattr(args, "fresh_bounds", False) and os.path.exists(path):
        kept = read_json(path)
        if kept.get("cmd") == cmd[1:]:
            return kept["out"], kept["git_head"]
    out, head = json.loads(run(cmd, 3600, what).stdout), git_head()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump({"cmd": cmd[1:], "out": out, "git_head": head}, f)
    return out, head


def compute_bounds(args, results):
    """bench/target_bound for the analytic fields of every mesh gmsh blossom ran on (targets 1c and 1d)."""
    binary = os.path.join(args.build, "bench", "target_bound")
    if not os.access(binary, os.X_OK):
        log(f"no {binary}: the reachability bound is left out (build the target_bound target)")
        return
    for res in results:
        tris = res["info"]["triangles"]
        if res["size"] <= args.optimal_max:
            res["max_pairs"] = bound_run(args, [binary, res["path"], res["fields"][0], "--max-pairs"],
                                         f"target_bound --max-pairs {res['name']}")[0]["max_pairs"]
        min_quads = -(-(tris - int(0.005 * tris)) // 2)
        res["bounds"] = {}
        for spec in res["fields"]:
            b, g = find(res["rows"], "gmsh blossom", spec), find(res["rows"], "greedy", spec)
            if spec == "boundary" or not (b and g) or b["note"]:
                continue
            # Self-check: ceilings a real pairing meets (repair's own means at its own quad count) must never be
            # excluded; a positive bound there would be a bug in the bound or in the scores it reads.
            r = find(res["rows"], "repair", spec)
            check = None
            if r:
                check = bound_run(args, [binary, res["path"], spec, repr(r["e_g"]), repr(r["e_d"]), str(r["quads"]),
                                         "1"], f"target_bound self-check {res['name']} {spec}")[0]["bound"]
            for key, ceiling in BOUND_CEILINGS.items():
                cmd = [binary, res["path"], spec, repr(1.05 * b["e_g"]), repr(ceiling(b, g)), str(min_quads),
                       "9" if tris <= 20000 else "3"]
                bound, head = bound_run(args, cmd, f"target_bound {res['name']} {spec}")
                log(f"  bound {key} {res['name']} {size_label(res['size'])} {spec}: {json.dumps(bound)}")
                if check is not None:
                    bound["self_check"] = check
                bound["git_head"] = head
                res["bounds"].setdefault(key, {})[spec] = bound


def cross_check(args, results):
    """Rows whose metrics figures differ from the convert JSON's for the same output (file names as measure_mesh)."""
    lines = []
    for res in results:
        label = f"{res['name']} {size_label(res['size'])}"
        for r in res["rows"]:
            if r["method"].startswith("gmsh"):
                continue
            cj = os.path.join(args.work, "out", f"{res['name']}_{size_label(res['size'])}_{r['method'].replace(' ', '_')}_"
                              f"{r['field'].split(':')[0]}_s{SMOOTH if r['smoothed'] else 0}_convert.json")
            try:
                conv = read_json(cj)
            except (OSError, ValueError):
                lines.append(f"- {label} {r['method']} {r['field']}: no convert JSON at {cj}")
                continue
            diffs = []
            for key, conv_key in (("quads", "quads"), ("triangles", "triangles"), ("e_g", "e_g"), ("e_d", "e_d"),
                                  ("e_t", "e_t"), ("min_sj", "min_scaled_jacobian"), ("inverted", "inverted_elements")):
                a, b = r[key], conv[conv_key]
                tolerance = 0.01 * abs(b) + 1e-4 if key in ("e_g", "e_d", "e_t", "min_sj") else 0  # file rounding
                if abs(a - b) > tolerance:
                    diffs.append(f"{key} {a:.6g} (metrics) vs {b:.6g} (convert)")
            if r["e_d"] == 0 and conv["e_d"] > 0:
                SUSPECT.add((label, r["method"], r["field"], r["smoothed"]))
            if diffs:
                warn = f"; convert warned: {'; '.join(conv['warnings'])}" if conv.get("warnings") else ""
                lines.append(f"- {label} {r['method']} {r['field']} {'smoothed' if r['smoothed'] else 'unsmoothed'}: "
                             f"{', '.join(diffs)} (min scaled Jacobian {r['min_sj']:.3g}){warn}")
    return lines


def machine():
    model = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = "unknown"
    try:
        with open("/proc/meminfo") as f:
            kb = int(re.search(r"MemTotal:\s+(\d+)", f.read()).group(1))
            mem = f"{kb / 1024 / 1024:.1f} GiB"
    except (OSError, AttributeError):
        pass
    return f"{os.cpu_count()} CPUs (nproc {len(os.sched_getaffinity(0))}), {model}, {mem} RAM, {platform.platform()}"


def git_head():
    """HEAD, and the source files that differ from it (the binaries are built from the working tree)."""
    try:
        head = subprocess.run(["git", "-C", ROOT, "log", "-1", "--format=%h %s"], capture_output=True, text=True,
                              timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--", "core", "client", "server",
                                "proto"], capture_output=True, text=True, timeout=10).stdout.split("\n")
        dirty = [line[3:] for line in dirty if line.strip()]
        return head + (f"` plus uncommitted changes to {', '.join(dirty)}" if dirty else "`")
    except (OSError, subprocess.TimeoutExpired):
        return "unknown`"


def write_doc(args, results, skipped, started, wall_s, path):
    out = []
    w = out.append
    w("# Quality: quadify's pairings against gmsh's recombination\n")
    w("Made by `bench/quality.py` (issue 4); rerun it to reproduce. Every e_g, e_d, e_t, scaled Jacobian and "
      "triangle count below was computed by `quadify metrics OUTPUT --field SPEC` on the written mesh, for "
      "quadify's outputs and gmsh's alike.\n")
    w(f"- Date: {started.strftime('%Y-%m-%d %H:%M UTC')}; total run time {wall_s / 60:.1f} min")
    if args.report_only:
        w(f"- This file was re-rendered from that run's WORK/results.json (and its convert JSONs) by "
          f"`bench/quality.py --report-only` at {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M UTC}")
    w(f"- Command: `{args.command}`")
    heads = sorted({b.get("git_head", "?") for res in results for q in res.get("bounds", {}).values()
                    for b in q.values()})
    if heads:
        w(f"- The reachability bounds (sections \"Could any pairing …\") were computed by `bench/target_bound` at "
          f"`{'`, `'.join(heads)}`")
    w(f"- Machine: {machine()} (shared with other work while it ran)")
    w(f"- quadify at `{args.git_head} (binaries from `{args.build}`); gmsh {args.gmsh_version} (Debian) through its "
      f"Python API")
    w("")
    w("## Method\n")
    w("- Meshes: gmsh, one thread, `Mesh.RandomSeed` 1, triangles only, msh 4.1, one physical surface (one "
      "region). Each geometry's sizes are scaled so its triangle count lands near the nominal size; the 1D mesh "
      "is then nudged (size × 1.002 at a time) until the boundary has an even number of nodes, which makes the "
      "triangle count even (T = 2V − V_b + 2h − 2), since gmsh's blossom refuses a surface with an odd count. "
      "`l_shape_odd` is nudged to an odd count instead, to exercise the odd case.")
    w("- quadify: `quadify convert MESH -o OUT --server ADDR --field SPEC --weight 0.5 --pairing P --smooth N "
      "--metrics-json J` against a `quadify-server --listen 127.0.0.1:0 --threads 1` started by the script, "
      "then `quadify metrics OUT --field SPEC --metrics-json M`. Time is `timings_ms.total` from J (the core's "
      "whole conversion: validation, field, scores, sorting, pairing, smoothing, metrics; not file or RPC "
      "transfer). At 1M triangles greedy and repair convert twice and keep the faster time (the figures of "
      "the first).")
    if args.smoothing_flag:
        w(f"- Smoothing: `--smooth {SMOOTH} {' '.join(args.smoothing_flag)}` (the CLI's guarded smoothing: a move "
          "is kept only if no element inverts and the star's worst scaled Jacobian stays at least 0.5, or as it was "
          "below that).")
    else:
        w(f"- Smoothing: `--smooth {SMOOTH}`. The CLI had no flag for guarded smoothing (`SMOOTHING_GUARDED` exists "
          "only in the RPC), so the smoothed rows use the CLI's Laplacian smoothing (the paper's).")
    w("- Fields: `uniform:30`, `circular:CX,CY` about the centre of the mesh's bounding box, `boundary` (the "
      "CLI's default boundary field). gmsh's result is field-independent and is measured against each field.")
    w("- gmsh: the same .msh opened with `gmsh.open`, `Mesh.RecombinationAlgorithm` 0 (simple) or 1 (blossom), "
      "`gmsh.model.mesh.recombine()` timed alone (wall clock), the result written as msh 4.1. The script checks "
      "the vertex tags and coordinates before and after and that 2·quads + triangles equals the input count. "
      f"`Mesh.RecombineOptimizeTopology` is set to {GMSH_TOPOLOGY_PASSES}: at its default (5) gmsh 4.8 removes and "
      "moves vertices after recombining (seen on l_shape_odd: 942 → 941 vertices, 46 moved), so it would no "
      "longer be a recombination of the same triangles.")
    w("- triangles left % = leftover triangles / input triangles × 100.")
    w("")
    w("## Meshes\n")
    w("| mesh | geometry | gmsh algorithm | triangles | vertices | parity | gmsh kept the vertices |")
    w("| --- | --- | --- | ---: | ---: | --- | --- |")
    for res in results:
        info = res["info"]
        kept = []
        for method, g in res["gmsh"].items():
            kept.append(f"{method.split()[1]}: {'yes' if g['same_vertices'] and g['triangles_conserved'] else 'NO'}"
                        f"{' (blossom refused: odd count)' if g.get('blossom_refused') and g['algorithm'] else ''}")
        w(f"| {res['name']} {size_label(res['size'])} | {info['geometry']} | "
          f"{ {6: '6 frontal-Delaunay', 5: '5 Delaunay'}[info['algorithm']] } | {info['triangles']} | "
          f"{info['vertices']} | {'odd' if info['triangles'] % 2 else 'even'} | {', '.join(kept) or '—'} |")
    w("")
    w("## Targets\n")
    disagreements = cross_check(args, results)  # also fills SUSPECT, which the e_d targets consult
    sections = evaluate(results)
    for title, lines, oks in sections:
        summary = "no figures" if not oks else (f"PASS on all {len(oks)}" if all(oks) else
                                                f"FAIL on {oks.count(False)} of {len(oks)}")
        w(f"### {title}: {summary}\n")
        out.extend(lines)
        w("")
    w("## Targets of issue 13: retriangulation before repair\n")
    w(f"- `flip`: `--pairing repair --retriangulate flip` (smoothed rows: `--smooth {SMOOTH}`); `remesh`: "
      f"`--pairing repair --retriangulate remesh` (smoothed rows: `--all-quad --smooth {SMOOTH}`, the paper's mesh 1B "
      "recipe). Each unsmoothed conversion also writes the triangulation it paired (`--write-retriangulated`), "
      "which the script compares with the input (vertices, boundary edges) with meshio.")
    w(f"- `{GMSH_QUAD}`: gmsh's own quad pipeline regenerated from the same geometry at the same size parameter as "
      "the triangle mesh (`Mesh.Algorithm` 8, `Mesh.RecombineAll` 1, `Mesh.RecombinationAlgorithm` 1, "
      "`Mesh.CrossFieldClosestPoint` 0, without which gmsh 4.8 crashes in algorithm 8), up to "
      f"{size_label(getattr(args, 'quadmesh_max', 100000))}; its time is generate(2)'s wall time. It follows the "
      "boundary's cross field only, and may re-discretize the boundary.\n")
    for title, lines, oks in evaluate_retriangulation(results):
        summary = "no figures" if not oks else (f"PASS on all {len(oks)}" if all(oks) else
                                                f"FAIL on {oks.count(False)} of {len(oks)}")
        w(f"### {title}: {summary}\n")
        out.extend(lines)
        w("")
    w("## Convert and metrics disagree\n")
    w("The script compares every quadify row's `quadify metrics` figures with the metrics `quadify convert` "
      "returned for the same output and field spec, and lists those that differ by more than 1 % (+ 1e-4; counts "
      "exactly). Differences with `boundary` mean the two commands build different boundary fields:\n")
    out.extend(disagreements or ["- nowhere"])
    w("")
    w("## Skipped or failed\n")
    w(f"`--pairing optimal` is run up to {size_label(args.optimal_max)} triangles: core/include/quadify/matching.hpp "
      "gives it as practical to about 100k (65 s at 938k), which would be six minutes per 1M mesh and field here. "
      "(In a trial by hand with a build from before commit fffc022, optimal on plate_hole_frontal 1M, 896922 "
      "triangles, crashed quadify-server with a segmentation fault after 99 s; that commit moved LEMON onto a "
      "thread with a larger stack for exactly this.) gmsh blossom is run up to "
      f"{size_label(args.blossom_max)} and gmsh simple up to {size_label(args.simple_max)}.\n")
    if skipped:
        out.extend(f"- {s}" for s in skipped)
    else:
        w("- nothing")
    w("")
    w("## Tables\n")
    w("One table per mesh; a = 0.5; time is `timings_ms.total` for quadify and the recombine() wall time for "
      "gmsh.\n")
    for res in results:
        w(f"### {res['name']} {size_label(res['size'])} ({res['info']['triangles']} triangles)\n")
        w("| method | field | smoothed | quads | triangles left % | e_g | e_d | e_t | min scaled Jacobian | time ms |")
        w("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for r in res["rows"]:
            w(f"| {r['method']}{' (' + r['note'] + ')' if r['note'] else ''} | {r['field']} | "
              f"{'yes' if r['smoothed'] else 'no'} | {r['quads']} | {fmt(r['left_pct'], 3)} | {fmt(r['e_g'])} | "
              f"{fmt(r['e_d'])} | {fmt(r['e_t'])} | {fmt(r['min_sj'])} | {r['ms']:.1f} |")
        w("")
    out += kept_sections(path)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(out))
    return sections


# Written by other benches into the same file (bench/surface_quality.cpp, bench/tensor_vs_samples.py, bench/flip_probe).
KEPT_SECTIONS = ("## Curved surfaces", "## Tensor attached vs the same directions as samples",
                 "## Flipping toward the field", "## Remeshing along the field")


def kept_sections(path):
    """The sections of the existing report that another bench wrote (KEPT_SECTIONS), as lines, to write back."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        text = f.read()
    kept = []
    for title in KEPT_SECTIONS:
        match = re.search(r"^" + re.escape(title) + r".*?(?=^## |\Z)", text, re.M | re.S)
        if match:
            kept += [""] + match.group(0).rstrip("\n").split("\n") + [""]
    return kept


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "_generate":
        child_generate(sys.argv[2], int(sys.argv[3]), sys.argv[4])
        return 0
    if len(sys.argv) > 1 and sys.argv[1] == "_quadmesh":
        child_quadmesh(sys.argv[2], float(sys.argv[3]), sys.argv[4])
        return 0
    if len(sys.argv) > 1 and sys.argv[1] == "_recombine":
        child_recombine(sys.argv[2], int(sys.argv[3]), sys.argv[4])
        return 0
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "quality"), help="cache and outputs")
    ap.add_argument("--build", default=os.path.join(ROOT, "build-quality"), help="build dir with the binaries")
    ap.add_argument("--sizes", default="1k,10k,100k,1M", help="nominal triangle counts, e.g. 1k,10k,100k,1M")
    ap.add_argument("--quick", action="store_true", help="sizes 2k,15k only (a couple of minutes)")
    ap.add_argument("--meshes", default=",".join(MESHES), help="which meshes (comma-separated)")
    ap.add_argument("--big", default=",".join(BIG_MESHES), help="meshes also made at sizes above 20k")
    ap.add_argument("--blossom-max", type=parse_size, default=100000, help="largest size for gmsh blossom")
    ap.add_argument("--simple-max", type=parse_size, default=1000000, help="largest size for gmsh simple")
    ap.add_argument("--retriangulations", default=",".join(RETRIANGULATIONS),
                    help="issue 13's methods to run (flip, remesh; empty: none)")
    ap.add_argument("--quadmesh-max", type=parse_size, default=100000,
                    help=f"largest size for {GMSH_QUAD} (gmsh's own quad mesher, with remesh)")
    ap.add_argument("--optimal-max", type=parse_size, default=100000,
                    help="largest size for --pairing optimal (at 0.9M quadify-server crashed after 99 s)")
    ap.add_argument("--time-twice-from", type=parse_size, default=1000000,
                    help="from this size, greedy, repair and the unsmoothed retriangulations convert twice "
                         "and the faster time is kept")
    ap.add_argument("--keep-max", type=parse_size, default=20000, help="delete quadify outputs above this size")
    ap.add_argument("--fresh-gmsh", action="store_true", help="redo gmsh recombinations even if cached")
    ap.add_argument("--fresh-bounds", action="store_true",
                    help="recompute every target_bound (else one kept from an earlier run of the same command is used)")
    ap.add_argument("--convert-timeout", type=float, default=40, help="seconds per convert per 100k triangles")
    ap.add_argument("--metrics-timeout", type=float, default=60, help="seconds per metrics per 100k triangles")
    ap.add_argument("--gmsh-timeout", type=float, default=900, help="seconds per gmsh child")
    ap.add_argument("--report-only", action="store_true", help="rewrite the doc from WORK/results.json")
    ap.add_argument("--bounds", action="store_true",
                    help="with --report-only: compute the reachability bounds too (build/bench/target_bound)")
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs", "QUALITY.md"), help="where to write the report")
    args = ap.parse_args()
    args.command = shlex.join(["bench/quality.py"] + sys.argv[1:])
    args.retriangulations = [m for m in args.retriangulations.split(",") if m]
    for m in args.retriangulations:
        if m not in RETRIANGULATIONS:
            ap.error(f"unknown retriangulation {m}; known: {', '.join(RETRIANGULATIONS)}")
    sizes = [2000, 15000] if args.quick else sorted(parse_size(s) for s in args.sizes.split(","))
    names = [n for n in args.meshes.split(",") if n]
    big = set(args.big.split(","))
    for n in names:
        if n not in MESHES:
            ap.error(f"unknown mesh {n}; known: {', '.join(MESHES)}")
    quadify = os.path.join(args.build, "client", "quadify")
    server_bin = os.path.join(args.build, "server", "quadify-server")
    for b in (quadify, server_bin):
        if not os.access(b, os.X_OK):
            ap.error(f"{b} not found; build with: ninja -C {args.build} quadify quadify-server")
    try:
        import gmsh
        args.gmsh_version = gmsh.GMSH_API_VERSION
    except ImportError:
        ap.error("no gmsh Python module: run with /usr/bin/python3 (Debian's python3-gmsh)")
    os.makedirs(args.work, exist_ok=True)
    if args.report_only:  # rewrite the doc from WORK/results.json of an earlier run
        saved = read_json(os.path.join(args.work, "results.json"))
        meta = saved["meta"]
        cli_build = args.build  # the binaries for --bounds: this run's, not the recorded run's
        for key in ("command", "build", "gmsh_version", "optimal_max", "blossom_max", "simple_max",
                    "smoothing_flag"):
            setattr(args, key, meta[key])
        args.quadmesh_max = meta.get("quadmesh_max", args.quadmesh_max)
        args.git_head = meta["git_head"]
        if args.bounds:
            compute_bounds(argparse.Namespace(build=cli_build, optimal_max=meta["optimal_max"]), saved["results"])
            with open(os.path.join(args.work, "results.json"), "w") as f:
                json.dump(saved, f, indent=1)
        write_doc(args, saved["results"], saved["skipped"], datetime.datetime.fromisoformat(meta["started"]),
                  meta["wall_s"], args.doc)
        log(f"wrote {args.doc} from {args.work}/results.json")
        return 0
    signal.signal(signal.SIGTERM, lambda *_: (_ for _ in ()).throw(KeyboardInterrupt()))
    started = datetime.datetime.now(datetime.timezone.utc)
    args.git_head = git_head()
    usage = run([quadify, "convert", "--help"], 30, "quadify convert --help").stdout
    args.smoothing_flag = ["--smoothing", "guarded"] if re.search(r"--smoothing\b.*guarded", usage) else []
    t0 = time.perf_counter()
    skipped = []
    plan = [(n, s) for s in sizes for n in names if s <= 20000 or n in big]
    skipped += [f"{n} at {size_label(s)}: not made (only {', '.join(sorted(big))} run above 20k, to keep the run "
                f"short)" for s in sizes for n in names if s > 20000 and n not in big]
    server = Server(server_bin, os.path.join(args.work, "server.log"))
    log(f"quadify-server at {server.address}; {len(plan)} meshes")
    results = []
    try:
        for name, size in plan:
            log(f"{name} {size_label(size)}")
            try:
                results.append(measure_mesh(args, quadify, server, name, size, skipped))
            except Failure as e:
                skipped.append(f"{name} {size_label(size)}: {e}")
                log(f"  FAILED {e}")
            if server.proc.poll() is not None:
                raise Failure(f"quadify-server exited with {server.proc.returncode} (log in {args.work})")
    finally:
        server.stop()
    compute_bounds(args, results)
    wall = time.perf_counter() - t0
    meta = {"command": args.command, "started": started.isoformat(), "wall_s": wall, "build": args.build,
            "gmsh_version": args.gmsh_version, "git_head": args.git_head, "optimal_max": args.optimal_max,
            "blossom_max": args.blossom_max, "simple_max": args.simple_max,
            "smoothing_flag": args.smoothing_flag, "quadmesh_max": args.quadmesh_max}
    with open(os.path.join(args.work, "results.json"), "w") as f:
        json.dump({"meta": meta, "results": results, "skipped": skipped}, f, indent=1)
    sections = write_doc(args, results, skipped, started, wall, args.doc)
    for title, _, oks in sections:
        log(f"{'PASS' if oks and all(oks) else 'FAIL' if oks else 'n/a '} {title}")
    log(f"wrote {args.doc} in {wall / 60:.1f} min")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Failure as e:
        print(f"quality.py: {e}", file=sys.stderr)
        sys.exit(1)
