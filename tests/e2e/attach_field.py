#!/usr/bin/python3
"""Writes a mesh as legacy VTK with analysis-like data arrays whose principal directions are known by hand, for
the attached-field end-to-end cases: R(θ) diag(3s, −s) R(θ)ᵀ with s > 0 varying over the mesh, so that the
principal directions are θ and θ + 90° everywhere.
  point data 'stress': (xx, yy, xy) per vertex (3 components: a planar tensor once `:tensor` says so)
  cell data 'sigma':   (xx, yy, zz, yz, xz, xy) per triangle, with out-of-plane parts the plane does not see
  cell data 'flow':    2-component vectors at θ + 90° per triangle
  point data 'zero':   zeros (3 components)
usage: attach_field.py INPUT OUTPUT.vtk [--degrees DEG] [--plain PLAIN.vtk]  (--plain: the mesh with no data)"""
import argparse

import meshio
import numpy as np


def rotated(degrees, major, minor):
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    return major * c * c + minor * s * s, major * s * s + minor * c * c, (major - minor) * c * s


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--degrees", type=float, default=25.0)
    ap.add_argument("--plain")
    args = ap.parse_args()
    mesh = meshio.read(args.input)
    tris = np.concatenate([c.data for c in mesh.cells if c.type == "triangle"])
    points = mesh.points[:, :3] if mesh.points.shape[1] == 3 else np.c_[mesh.points, np.zeros(len(mesh.points))]
    nv, nt = len(points), len(tris)
    sv = 1 + 0.5 * np.sin(0.7 * np.arange(nv))
    st = 1 + 0.5 * np.cos(0.3 * np.arange(nt))
    xx, yy, xy = rotated(args.degrees, 3 * sv, -sv)
    stress = np.c_[xx, yy, xy]
    xx, yy, xy = rotated(args.degrees, 3 * st, -st)
    sigma = np.c_[xx, yy, 7 * st, 0.25 * st, -0.5 * st, xy]
    angle = np.radians(args.degrees + 90)
    flow = np.c_[(1 + np.arange(nt) % 5) * np.cos(angle), (1 + np.arange(nt) % 5) * np.sin(angle)]
    out = meshio.Mesh(points, [("triangle", tris)], point_data={"stress": stress, "zero": np.zeros((nv, 3))},
                      cell_data={"sigma": [sigma], "flow": [flow]})
    out.write(args.output, binary=False)
    if args.plain:
        meshio.Mesh(points, [("triangle", tris)]).write(args.plain, binary=False)


if __name__ == "__main__":
    main()
