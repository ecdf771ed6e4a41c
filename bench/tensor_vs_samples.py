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
                            [--weight A] [--pairing P] [--work DIR] [--check]
--plate-triangles N meshes examples/plate_with_hole.geo with gmsh at the element size that gives about N triangles
(instead of --mesh). --check exits 1 unless the attached tensor's e_d is at most the samples' by both measures."""
import argparse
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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--mesh", default=os.path.join(ROOT, "tests", "data", "plate_hole.msh"))
    ap.add_argument("--plate-triangles", type=int, help="mesh the plate with gmsh instead (about N triangles)")
    ap.add_argument("--center", default="1.4,1")
    ap.add_argument("--radius", type=float, default=0.5)
    ap.add_argument("--work")
    ap.add_argument("--weight", default="0.5", help="a of eq. 8, as convert's --weight")
    ap.add_argument("--pairing", default="repair", help="as convert's --pairing")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    center = np.array([float(v) for v in args.center.split(",")])
    work = args.work or tempfile.mkdtemp(prefix="tensor_vs_samples.")
    os.makedirs(work, exist_ok=True)
    if args.plate_triangles:
        args.mesh = plate_mesh(args.plate_triangles, work)
    client = os.path.join(args.build, "client", "quadify")
    server_bin = os.path.join(args.build, "server", "quadify-server")

    mesh = meshio.read(args.mesh)
    tris = np.concatenate([c.data for c in mesh.cells if c.type == "triangle"])
    used = np.unique(tris)  # quadify drops unused vertices: keep the numbering the same
    renumber = np.full(len(mesh.points), -1)
    renumber[used] = np.arange(len(used))
    points = np.c_[mesh.points[used, :2], np.zeros(len(used))]
    tris = renumber[tris]
    stress = kirsch(points, center, args.radius)
    input_vtk = os.path.join(work, "plate.vtk")
    meshio.Mesh(points, [("triangle", tris)], point_data={"stress": stress}).write(input_vtk, binary=False)
    samples = os.path.join(work, "samples.csv")
    np.savetxt(samples, np.c_[points[:, :2], major_direction(stress)], delimiter=",", fmt="%.17g")

    server = subprocess.Popen([server_bin, "--listen", "127.0.0.1:0", "--threads", "2"], stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True)
    try:
        port = re.match(r"quadify-server listening on port (\d+)", server.stdout.readline()).group(1)
        results = {}
        for name, field in (("tensor", "point-data:stress:tensor"), ("samples", "samples:" + samples)):
            out = os.path.join(work, name + ".vtk")
            subprocess.run([client, "convert", input_vtk, "-o", out, "--server", "127.0.0.1:" + port, "--field", field,
                            "--weight", args.weight, "--pairing", args.pairing, "--metrics-json", os.path.join(work, name + ".convert.json")], check=True,
                           stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
            measured = os.path.join(work, name + ".metrics.json")
            subprocess.run([client, "metrics", out, "--field", "point-data:stress:tensor", "--field-file", input_vtk,
                            "--metrics-json", measured], check=True, stderr=subprocess.DEVNULL,
                           stdout=subprocess.DEVNULL)
            m = json.load(open(measured))
            e_d, quads = analytic_e_d(out, center, args.radius)
            results[name] = {"quads": m["quads"], "triangles": m["triangles"], "e_g": m["e_g"], "e_d_metrics": m["e_d"],
                             "e_d_analytic": e_d}
            assert quads == m["quads"]
    finally:
        server.terminate()
        server.wait(timeout=10)

    label = (f"examples/plate_with_hole.geo by gmsh (--plate-triangles {args.plate_triangles})"
             if args.plate_triangles else os.path.relpath(args.mesh, ROOT))
    print(f"mesh {label}: {len(points)} vertices, {len(tris)} triangles; Kirsch about "
          f"({center[0]:g}, {center[1]:g}), a = {args.radius:g}; --pairing {args.pairing} --weight {args.weight}")
    print("| field sent | quads | triangles | e_g | e_d (quadify metrics, tensor) | e_d (numpy, analytic tensor) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, label in (("tensor", "tensor attached (point-data)"), ("samples", "principal directions as samples")):
        r = results[name]
        print(f"| {label} | {r['quads']} | {r['triangles']} | {r['e_g']:.4f} | {r['e_d_metrics']:.4f} | "
              f"{r['e_d_analytic']:.4f} |")
    t, s = results["tensor"], results["samples"]
    ok = t["e_d_metrics"] <= s["e_d_metrics"] and t["e_d_analytic"] <= s["e_d_analytic"]
    print(f"tensor e_d <= samples e_d: {'PASS' if ok else 'FAIL'} (metrics {t['e_d_metrics']:.5f} vs "
          f"{s['e_d_metrics']:.5f}, analytic {t['e_d_analytic']:.5f} vs {s['e_d_analytic']:.5f})")
    return 0 if ok or not args.check else 1


if __name__ == "__main__":
    sys.exit(main())
