#!/usr/bin/python3
"""Files quadify WRITES (.msh 4.1 and .vtk, ASCII and binary, .obj; planar and 3D) must read correctly in meshio and,
for .msh and .vtk, in gmsh.

Usage: interop_write.py WRITE_SAMPLE MESH_DUMP WORK_DIR
The sample mesh is built here independently of write_sample.cpp, from the same description: a 3 x 2 grid with
corners (1.5 i + 0.25 j, 0.75 j - 0.125), vertex i + 4 j; columns 0-1 quads, column 2 two triangles per cell;
region 1 = column 0, region 2 = the rest; the 3 bottom edges tagged 7.
"""
import os
import subprocess
import sys

from peers import Checker, Mesh, edge_key, face_key, import_peers, point

gmsh, meshio = import_peers()
write_sample, _, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)


def expected(surface):
    """The sample; with `surface` its vertices lifted to z = 0.5 i^2 - 0.25 j (a curved sheet)."""
    xy = [(1.5 * i + 0.25 * j, 0.75 * j - 0.125, 0.5 * i * i - 0.25 * j if surface else 0.0)
          for j in range(3) for i in range(4)]

    def v(i, j):
        return xy[i + 4 * j]

    m = Mesh()
    m.vertices = [point(p) for p in xy]
    for j in range(2):
        for i in range(2):
            m.quads.append((face_key([v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]), 1 if i == 0 else 2))
        m.triangles.append((face_key([v(2, j), v(3, j), v(3, j + 1)]), 2))
        m.triangles.append((face_key([v(2, j), v(3, j + 1), v(2, j + 1)]), 2))
    m.edges = [(edge_key(v(i, 0), v(i + 1, 0)), 7) for i in range(3)]
    return m


def from_meshio(mesh, region_array):
    """Our sample as meshio read it; regions from `region_array` (None: the format has none)."""
    m = Mesh()
    m.vertices = [point(p) for p in mesh.points]
    for block_index, block in enumerate(mesh.cells):
        regions = mesh.cell_data[region_array][block_index] if region_array else None
        for c, cell in enumerate(block.data):
            region = int(regions[c]) if regions is not None else None
            corners = [mesh.points[v] for v in cell]
            if block.type == "triangle":
                m.triangles.append((face_key(corners), region))
            elif block.type == "quad":
                m.quads.append((face_key(corners), region))
            elif block.type == "line":
                m.edges.append((edge_key(*corners), region))
            else:
                raise RuntimeError(f"unexpected meshio cell type {block.type}")
    return m


def from_gmsh_entities(path):
    """Our .vtk as gmsh reads it: nodes, and the faces of every entity (a .vtk has no physical groups)."""
    gmsh.initialize(readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    try:
        gmsh.open(path)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        xyz = {int(t): (coords[3 * k], coords[3 * k + 1], coords[3 * k + 2]) for k, t in enumerate(tags)}
        m = Mesh()
        m.vertices = [point(p) for p in xyz.values()]
        for dim, entity in gmsh.model.getEntities(2):
            types, element_tags, node_tags = gmsh.model.mesh.getElements(dim, entity)
            for t, elements, nodes in zip(types, element_tags, node_tags):
                n = gmsh.model.mesh.getElementProperties(t)[3]
                faces = m.triangles if n == 3 else m.quads
                for e in range(len(elements)):
                    faces.append((face_key([xyz[int(nodes[n * e + k])] for k in range(n)]), None))
        return m, sorted({p[2] for p in xyz.values()})
    finally:
        gmsh.finalize()


def from_gmsh(path):
    """Our .msh as gmsh itself reads it: nodes, elements of each physical group."""
    gmsh.initialize(readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    try:
        gmsh.open(path)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        xyz = {int(t): (coords[3 * k], coords[3 * k + 1], coords[3 * k + 2]) for k, t in enumerate(tags)}
        m = Mesh()
        m.vertices = [point(p) for p in xyz.values()]
        z = sorted({p[2] for p in xyz.values()})
        seen = set()
        for dim, physical in gmsh.model.getPhysicalGroups():
            for entity in gmsh.model.getEntitiesForPhysicalGroup(dim, physical):
                types, element_tags, node_tags = gmsh.model.mesh.getElements(dim, entity)
                for t, elements, nodes in zip(types, element_tags, node_tags):
                    name, _, _, n, _, _ = gmsh.model.mesh.getElementProperties(t)
                    for e in range(len(elements)):
                        seen.add(int(elements[e]))
                        corners = [xyz[int(nodes[n * e + k])] for k in range(n)]
                        if n == 3 and dim == 2:
                            m.triangles.append((face_key(corners), physical))
                        elif n == 4 and dim == 2:
                            m.quads.append((face_key(corners), physical))
                        elif n == 2 and dim == 1:
                            m.edges.append((edge_key(*corners), physical))
                        else:
                            raise RuntimeError(f"unexpected gmsh element {name}")
        all_types, all_tags, _ = gmsh.model.mesh.getElements()
        total = sum(len(t) for t in all_tags)
        return m, z, total, len(seen)
    finally:
        gmsh.finalize()


check = Checker()
cases = [(".msh", "gmsh:physical", False), (".vtk", "region", False), (".obj", None, False),
         (".msh", "gmsh:physical", True), (".vtk", "region", True)]
for (ext, region_array, binary), surface in [(c, s) for s in (False, True) for c in cases]:
    want = expected(surface)
    path = os.path.join(work, ("surface_" if surface else "") + ("binary" if binary else "sample") + ext)
    subprocess.run([write_sample, path] + (["--binary"] if binary else []) + (["--surface"] if surface else []),
                   check=True, timeout=60)
    z_wanted = sorted({p[2] for p in want.vertices})
    if surface:
        ext += " (surface)"
    if binary:
        ext += " (binary)"
        with open(path, "rb") as f:
            head = f.read(200)
        check.equal(f"{ext}: says it is binary", b"4.1 1 8" in head or b"\nBINARY\n" in head, True)
    mesh = meshio.read(path)
    check.equal(f"meshio {ext}: cell types", sorted({b.type for b in mesh.cells}),
                sorted(["triangle", "quad"] + (["line"] if ext.startswith(".msh") else [])))
    check.equal(f"meshio {ext}: z coordinates", sorted({round(float(p[2]), 9) for p in mesh.points}), z_wanted)
    got = from_meshio(mesh, region_array)
    check.compare(f"meshio reads our {ext}", got, want, regions=region_array is not None, edges=ext.startswith(".msh"))
    if ext.startswith(".vtk"):
        got, z = from_gmsh_entities(path)
        check.equal(f"gmsh {ext}: z coordinates", [round(v, 9) for v in z], z_wanted)
        check.compare(f"gmsh reads our {ext}", got, want, regions=False, edges=False)
    if ext.startswith(".msh"):
        got, z, total, grouped = from_gmsh(path)
        check.equal(f"gmsh {ext}: z coordinates", [round(v, 9) for v in z], z_wanted)
        check.equal(f"gmsh {ext}: every element in a physical group", grouped, total)
        check.compare(f"gmsh reads our {ext}", got, want)
check.finish("interop_write")
