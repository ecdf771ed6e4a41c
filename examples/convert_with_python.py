#!/usr/bin/env python3
"""Converts examples/plate_with_hole.msh to quads through a quadify server, from Python via meshio.

Usage: examples/convert_with_python.py [INPUT.msh [OUTPUT.vtu]] [--server TARGET]
(defaults: examples/plate_with_hole.msh, out/plate_with_hole_quads.vtu, $QUADIFY_SERVER or 127.0.0.1:50051).
Needs the build's Python stubs: PYTHONPATH=build/python:python /usr/bin/python3 examples/convert_with_python.py
"""

import argparse
from pathlib import Path

import meshio

import quadify

here = Path(__file__).resolve().parent
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("input", nargs="?", default=here / "plate_with_hole.msh")
parser.add_argument("output", nargs="?", default=here.parent / "out" / "plate_with_hole_quads.vtu")
parser.add_argument("--server", default=quadify.default_target())
args = parser.parse_args()

mesh = meshio.read(args.input)
quads = quadify.convert_meshio(mesh, args.server, field=quadify.Boundary(), pairing="repair", smoothing_iterations=5)
Path(args.output).parent.mkdir(parents=True, exist_ok=True)
quads.write(args.output)

m = quads.quadify.metrics
print(f"{args.output}: {m['quads']} quads, {m['triangles']} triangles; "
      f"e_g {m['mean_e_g']:.4f}, e_d {m['mean_e_d']:.4f}, min scaled Jacobian {m['min_scaled_jacobian']:.3f}")
