#!/usr/bin/python3
"""Issue 9's figure "with the attached field from a tensor, e_d measured against the tensor's principal directions is
at least as low as with the same directions sent as samples", on a plate with a hole under uniaxial tension.

The tensor is Kirsch's analytic stress about a circular hole of radius a at (cx, cy) under tension along x (the
infinite-plate solution, an analysis-like field that turns around the hole), one value (xx, yy, xy) per vertex.
quadify converts the plate twice: once with the tensor attached (--field point-data:stress:tensor), once with its
major principal direction at every vertex sent as samples (--field samples:FILE.csv, eq. 9). Both outputs are then
measured against the tensor's principal directions two ways:
  metrics:  `quadify metrics OUT --field point-data:stress:tensor --field-file INPUT.vtk` (the tensor on the input's
            vertices, read on each quad's two source triangles, as convert reads it);
  analytic: eq. 7 computed here, in numpy, with the direction of the analytic tensor at each quad's area centroid.
usage: tensor_vs_samples.py --build BUILD [--mesh MESH.msh | --plate-triangles N] [--center CX,CY] [--radius A]
                            [--weight A] [--pairing P] [--rotate DEG | --rotations DEGS] [--work DIR] [--check]
       tensor_vs_samples.py --build BUILD --table SIZES [--check]   (SIZES: e.g. 10000,100000; empty: small only)
--plate-triangles N meshes examples/plate_with_hole.geo with gmsh at the element size that gives about N triangles
(instead of --mesh). --rotate DEG sends both fields turned by a small angle about z while both measures stay on
the tensor itself: how far e_d moves under a change of the field too small to matter (the pairing's scatter);
--rotations DEGS runs each angle of a list and counts the verdicts.
--table runs every mesh × pairing × a (docs/QUALITY.md's table) and prints a markdown row per run.
--check exits 1 unless the attached tensor's e_d is at most the samples' by both measures (in every run)."""
import argparse
import contextlib
import json
import os
import re
import subprocess
import sys
import tempfile

import meshio
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def kirsch(points, center, a, tension=1.0):
    """(xx, yy, xy) of the stress about a hole of radius a at `center` under `tension` along x (Kirsch 1898)."""
    d = points[:, :2] - center
    r2 = np.maximum((d ** 2).sum(1), a * a)
    t = np.arctan2(d[:, 1], d[:, 0])
    q2, q4 = a * a / r2, (a * a / r2) ** 2
    s = tension / 2
    rr = s * (1 - q2) + s * (1 - 4 * q2 + 3 * q4) * np.cos(2 * t)
    tt = s * (1 + q2) - s * (1 + 3 * q4) * np.cos(2 * t)
    rt = -s * (1 + 2 * q2 - 3 * q4) * np.sin(2 * t)
    c, sn = np.cos(t), np.sin(t)
    xx = rr * c * c + tt * sn * sn - 2 * rt * sn * c
    yy = rr * sn * sn + tt * c * c + 2 * rt * sn * c
    xy = (rr - tt) * sn * c + rt * (c * c - sn * sn)
    return np.c_[xx, yy, xy]


def major_direction(tensor):
    """Unit eigenvector of the larger eigenvalue of each (xx, yy, xy), as (dx, dy)."""
    phi = 0.5 * np.arctan2(2 * tensor[:, 2], tensor[:, 0] - tensor[:, 1])
    return np.c_[np.cos(phi), np.sin(phi)]


def rotated(tensor, angle):
    """Each (xx, yy, xy) turned by `angle` about z: R T Rᵀ."""
    c, s = np.cos(angle), np.sin(angle)
    xx, yy, xy = tensor.T
    return np.c_[c * c * xx - 2 * c * s * xy + s * s * yy, s * s * xx + 2 * c * s * xy + c * c * yy,
                 c * s * (xx - yy) + (c * c - s * s) * xy]


def eq7(quads_xy, d):
    """Eq. 7 per quad (corners counter-clockwise, unit d), as quality.cpp's directionality_error."""
    n = np.c_[-d[:, 1], d[:, 0]]
    total = np.zeros(len(quads_xy))
    for k in range(4):
        e = quads_xy[:, (k + 1) % 4] - quads_xy[:, k]
        length = np.linalg.norm(e, axis=1)
        total += np.maximum(np.abs((e * d).sum(1)), np.abs((e * n).sum(1))) / length
    return np.clip((2 + np.sqrt(2)) * (1 - total / 4), 0, 1)


def area_centroids(q):
    """Area centroid of each quad (fan from corner 0), as geometry.cpp's quad_centroid."""
    c, area = np.zeros((len(q), 2)), np.zeros(len(q))
    for a, b in ((1, 2), (2, 3)):
        u, v = q[:, a] - q[:, 0], q[:, b] - q[:, 0]
        w = 0.5 * (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        c += w[:, None] * (q[:, 0] + q[:, a] + q[:, b]) / 3
        area += w
    return c / area[:, None]


def analytic_e_d(path, center, a):
    mesh = meshio.read(path)
    quads = np.concatenate([c.data for c in mesh.cells if c.type == "quad"])
    q = mesh.points[:, :2][quads]
    centroids = area_centroids(q)
    d = major_direction(kirsch(centroids, center, a))
    return float(eq7(q, d).mean()), len(quads)


def plate_mesh(triangles, work):
    """examples/plate_with_hole.geo meshed by gmsh with about `triangles` triangles (the .geo's 0.09 gives ~2200)."""
    import gmsh
    path = os.path.join(work, f"plate_{triangles}.msh")
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(os.path.join(ROOT, "examples", "plate_with_hole.geo"))
        size = 0.09 * (2199 / triangles) ** 0.5
        gmsh.option.setNumber("Mesh.MeshSizeMin", size)
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.model.mesh.generate(2)
        gmsh.write(path)
    finally:
        gmsh.finalize()
    return path


def prepare(mesh_path, center, radius, rotate, work):
    """The plate's input file with the tensor (and, turned by `rotate` degrees, the one sent) and the samples file."""
    with contextlib.redirect_stdout(sys.stderr):  # meshio's warnings print a blank line: keep stdout the table's
        return write_inputs(mesh_path, center, radius, rotate, work)


def write_inputs(mesh_path, center, radius, rotate, work):
    os.makedirs(work, exist_ok=True)
    mesh = meshio.read(mesh_path)
    tris = np.concatenate([c.data for c in mesh.cells if c.type == "triangle"])
    used = np.unique(tris)  # quadify drops unused vertices: keep the numbering the same
    renumber = np.full(len(mesh.points), -1)
    renumber[used] = np.arange(len(used))
    points = np.c_[mesh.points[used, :2], np.zeros(len(used))]
    tris = renumber[tris]
    stress = kirsch(points, center, radius)
    files = {"input": os.path.join(work, "plate.vtk"), "samples": os.path.join(work, "samples.csv")}
    meshio.Mesh(points, [("triangle", tris)], point_data={"stress": stress}).write(files["input"], binary=False)
    files["sent"], sent = files["input"], stress  # what both outputs are measured against, and what is sent
    if rotate:  # both fields sent turned by the same small angle; the measures stay on the tensor itself
        files["sent"], sent = os.path.join(work, "sent.vtk"), rotated(stress, np.radians(rotate))
        meshio.Mesh(points, [("triangle", tris)], point_data={"stress": sent}).write(files["sent"], binary=False)
    np.savetxt(files["samples"], np.c_[points[:, :2], major_direction(sent)], delimiter=",", fmt="%.17g")
    return files, len(points), len(tris)


def compare(client, address, files, pairing, weight, center, radius, work):
    """Both conversions, each measured both ways: {"tensor": {...}, "samples": {...}}."""
    results = {}
    for name, field in (("tensor", "point-data:stress:tensor"), ("samples", "samples:" + files["samples"])):
        out = os.path.join(work, name + ".vtk")
        subprocess.run([client, "convert", files["sent"], "-o", out, "--server", address, "--field", field,
                        "--weight", weight, "--pairing", pairing], check=True, stderr=subprocess.DEVNULL,
                       stdout=subprocess.DEVNULL)
        measured = os.path.join(work, name + ".metrics.json")
        subprocess.run([client, "metrics", out, "--field", "point-data:stress:tensor", "--field-file", files["input"],
                        "--metrics-json", measured], check=True, stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
        m = json.load(open(measured))
        e_d, quads = analytic_e_d(out, center, radius)
        assert quads == m["quads"]
        a = float(weight)
        results[name] = {"quads": m["quads"], "triangles": m["triangles"], "e_g": m["e_g"], "e_d_metrics": m["e_d"],
                         "e_d_analytic": e_d, "score": a * m["e_d"] + (1 - a) * m["e_g"]}
    t, s = results["tensor"], results["samples"]
    results["holds"] = t["e_d_metrics"] <= s["e_d_metrics"] and t["e_d_analytic"] <= s["e_d_analytic"]
    return results


def table_meshes(sizes, work):
    """The table's meshes: the three small plates in the repo, then the .geo meshed by gmsh at each size."""
    meshes = [("plate_hole", os.path.join(ROOT, "tests", "data", "plate_hole.msh")),
              ("plate_with_hole example", os.path.join(ROOT, "examples", "plate_with_hole.msh")),
              ("plate_hole_delaunay", os.path.join(ROOT, "tests", "data", "plate_hole_delaunay.msh"))]
    return meshes + [(f"gmsh plate --plate-triangles {n}", plate_mesh(n, work)) for n in sizes]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--mesh", default=os.path.join(ROOT, "tests", "data", "plate_hole.msh"))
    ap.add_argument("--plate-triangles", type=int, help="mesh the plate with gmsh instead (about N triangles)")
    ap.add_argument("--center", default="1.4,1")
    ap.add_argument("--radius", type=float, default=0.5)
    ap.add_argument("--rotate", type=float, default=0,
                    help="send both fields turned by DEG about z (measured unturned): the pairing's scatter")
    ap.add_argument("--rotations", metavar="DEGS", help="--rotate each of DEGS (e.g. 0,0.001,-0.001) in turn: a row "
                    "per angle and how often the verdict holds")
    ap.add_argument("--work")
    ap.add_argument("--weight", default="0.5", help="a of eq. 8, as convert's --weight")
    ap.add_argument("--pairing", default="repair", help="as convert's --pairing")
    ap.add_argument("--table", metavar="SIZES", help="every mesh (the 3 small ones and gmsh plates of SIZES "
                    "triangles, e.g. 10000,100000) × greedy/repair/optimal × a = 0.5/1: a markdown table")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    center = np.array([float(v) for v in args.center.split(",")])
    work = args.work or tempfile.mkdtemp(prefix="tensor_vs_samples.")
    os.makedirs(work, exist_ok=True)
    client = os.path.join(args.build, "client", "quadify")
    server_bin = os.path.join(args.build, "server", "quadify-server")
    server = subprocess.Popen([server_bin, "--listen", "127.0.0.1:0", "--threads", "2"], stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True)
    try:
        address = "127.0.0.1:" + re.match(r"quadify-server listening on port (\d+)", server.stdout.readline()).group(1)
        if args.table is not None:
            return print_table(args, client, address, center, work)
        if args.plate_triangles:
            args.mesh = plate_mesh(args.plate_triangles, work)
        if args.rotations:
            return print_scatter(args, client, address, center, work)
        files, vertices, triangles = prepare(args.mesh, center, args.radius, args.rotate, work)
        results = compare(client, address, files, args.pairing, args.weight, center, args.radius, work)
    finally:
        server.terminate()
        server.wait(timeout=10)

    label = (f"examples/plate_with_hole.geo by gmsh (--plate-triangles {args.plate_triangles})"
             if args.plate_triangles else os.path.relpath(args.mesh, ROOT))
    print(f"mesh {label}: {vertices} vertices, {triangles} triangles; Kirsch about ({center[0]:g}, {center[1]:g}), "
          f"radius {args.radius:g}; --pairing {args.pairing} --weight {args.weight}"
          + (f"; both fields sent turned by {args.rotate:g} degrees" if args.rotate else ""))
    print("| field sent | quads | triangles | e_g | e_d (quadify metrics, tensor) | e_d (numpy, analytic tensor) | "
          "a·e_d + (1−a)·e_g |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for name, label in (("tensor", "tensor attached (point-data)"), ("samples", "principal directions as samples")):
        r = results[name]
        print(f"| {label} | {r['quads']} | {r['triangles']} | {r['e_g']:.4f} | {r['e_d_metrics']:.4f} | "
              f"{r['e_d_analytic']:.4f} | {r['score']:.4f} |")
    t, s = results["tensor"], results["samples"]
    print(f"tensor e_d <= samples e_d: {'PASS' if results['holds'] else 'FAIL'} (metrics {t['e_d_metrics']:.5f} vs "
          f"{s['e_d_metrics']:.5f}, analytic {t['e_d_analytic']:.5f} vs {s['e_d_analytic']:.5f})")
    return 0 if results["holds"] or not args.check else 1


def print_scatter(args, client, address, center, work):
    import statistics
    angles = [float(d) for d in args.rotations.split(",")]
    print(f"mesh {os.path.relpath(args.mesh, ROOT) if not args.plate_triangles else args.plate_triangles}: "
          f"--pairing {args.pairing} --weight {args.weight}, both fields sent turned by each angle")
    print("| turned (degrees) | e_d tensor (metrics / analytic) | e_d samples (metrics / analytic) | holds |")
    print("| ---: | ---: | ---: | --- |")
    runs = []
    for angle in angles:
        files, _, _ = prepare(args.mesh, center, args.radius, angle, work)
        r = compare(client, address, files, args.pairing, args.weight, center, args.radius, work)
        runs.append(r)
        t, s = r["tensor"], r["samples"]
        print(f"| {angle:g} | {t['e_d_metrics']:.5f} / {t['e_d_analytic']:.5f} | {s['e_d_metrics']:.5f} / "
              f"{s['e_d_analytic']:.5f} | {'yes' if r['holds'] else 'no'} |", flush=True)
    spread = {name: [r[name]["e_d_metrics"] for r in runs] for name in ("tensor", "samples")}
    print(f"holds in {sum(r['holds'] for r in runs)} of {len(runs)}; e_d (metrics) tensor "
          f"{statistics.mean(spread['tensor']):.5f} ± {statistics.pstdev(spread['tensor']):.5f}, samples "
          f"{statistics.mean(spread['samples']):.5f} ± {statistics.pstdev(spread['samples']):.5f} (mean ± sd)")
    return 0


def print_table(args, client, address, center, work):
    sizes = [int(n) for n in args.table.split(",") if n]
    print("| mesh (triangles) | pairing | a | quads tensor / samples | e_d tensor (metrics / analytic) | "
          "e_d samples (metrics / analytic) | a·e_d + (1−a)·e_g tensor / samples | holds |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | --- |")
    failed = 0
    for name, path in table_meshes(sizes, work):
        files, _, triangles = prepare(path, center, args.radius, args.rotate, work)
        for pairing in ("greedy", "repair", "optimal"):
            for weight in ("0.5", "1"):
                r = compare(client, address, files, pairing, weight, center, args.radius, work)
                t, s = r["tensor"], r["samples"]
                failed += not r["holds"]
                print(f"| {name} ({triangles}) | {pairing} | {weight} | {t['quads']} / {s['quads']} | "
                      f"{t['e_d_metrics']:.4f} / {t['e_d_analytic']:.4f} | {s['e_d_metrics']:.4f} / "
                      f"{s['e_d_analytic']:.4f} | {t['score']:.4f} / {s['score']:.4f} | "
                      f"{'yes' if r['holds'] else 'no'} |", flush=True)
    return 1 if failed and args.check else 0


if __name__ == "__main__":
    sys.exit(main())
