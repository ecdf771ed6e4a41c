#!/usr/bin/python3
"""A held-out graded mesh for remesh (issue 13): not one of bench/quality.py's, so that a rule tuned on the airfoils
can be checked on a domain it was not tuned on.

  bench/graded_ellipse.py OUT.msh FINE COARSE [ALGORITHM] [--from hole|top]

The box [0, 3] × [0, 1.6] with an elliptical hole (semi-axes 0.35 and 0.12, centre (1.1, 0.7), turned 0.4 rad),
meshed by gmsh (Debian's python3-gmsh; /usr/bin/python3) with its mesh size FINE within 0.05 of the hole (--from
top: of the box's top side), COARSE from 1.2 on and between them graded (a Threshold field on the distance to it),
and not taken from the boundary. ALGORITHM is gmsh's Mesh.Algorithm (6, Frontal-Delaunay, by default; 5 is
Delaunay). Prints the file and its triangle count. The sizes docs/QUALITY.md (session 22) used are there.
"""
import os
import sys

import gmsh

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from quality import graded_by_distance  # noqa: E402 (bench/quality.py, beside this file)


def main():
    args = sys.argv[1:]
    grade_from = "hole"
    if "--from" in args:
        at = args.index("--from")
        grade_from = args[at + 1] if at + 1 < len(args) else ""
        del args[at:at + 2]
    if len(args) not in (3, 4) or grade_from not in ("hole", "top"):
        sys.exit(__doc__)
    out, fine, coarse = args[0], float(args[1]), float(args[2])
    algorithm = int(args[3]) if len(args) == 4 else 6
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        occ = gmsh.model.occ
        box = occ.addRectangle(0, 0, 0, 3, 1.6)
        ellipse = occ.addEllipse(1.1, 0.7, 0, 0.35, 0.12)
        occ.rotate([(1, ellipse)], 1.1, 0.7, 0, 0, 0, 1, 0.4)
        hole = occ.addPlaneSurface([occ.addCurveLoop([ellipse])])
        occ.cut([(2, box)], [(2, hole)])
        occ.synchronize()
        def inside(c):  # the hole's curve: its bounding box strictly inside the box
            x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(1, c)
            return x0 > 1e-6 and y0 > 1e-6 and x1 < 3 - 1e-6 and y1 < 1.6 - 1e-6

        def top(c):
            return gmsh.model.getBoundingBox(1, c)[1] > 1.6 - 1e-6

        curves = [c for _, c in gmsh.model.getEntities(1) if (inside if grade_from == "hole" else top)(c)]
        field = gmsh.model.mesh.field
        distance = field.add("Distance")
        field.setNumbers(distance, "EdgesList", curves)
        field.setNumber(distance, "NumPointsPerCurve", 400)
        graded_by_distance(gmsh, distance, fine, coarse, 0.05, 1.2)
        gmsh.option.setNumber("Mesh.Algorithm", algorithm)
        gmsh.model.mesh.generate(2)
        gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
        gmsh.write(out)
        print(out, len(gmsh.model.mesh.getElementsByType(2)[0]))
    finally:
        gmsh.finalize()


if __name__ == "__main__":
    main()
