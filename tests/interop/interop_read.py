#!/usr/bin/python3
"""Files the peers WRITE must read in quadify with the same counts, coordinates, regions and tagged edges.

Usage: interop_read.py WRITE_SAMPLE MESH_DUMP WORK_DIR
gmsh meshes a 3 x 2 rectangle in two physical surfaces (left: triangles, region 1; right: recombined quads,
region 2) with a physical line (tag 5) along the bottom, and writes .msh 4.1 and 2.2 (ASCII and binary) and
.vtk and .stl (ASCII and binary). meshio reads gmsh's .msh and writes .msh 4.1/2.2 (ASCII and binary), .vtk
(legacy 4.2 and 5.1 layouts, ASCII and binary), .obj, .off and .stl (ASCII and binary). Triangle's .node/.ele pair has no writer in either peer,
so a few lines below write it (0- and 1-based) from meshio's triangles.
Not covered by a peer: gmsh writes neither .obj nor .off; meshio's .off writer keeps triangles only (it drops
quads with a warning), so quads in .off are covered by the unit tests alone.
"""
import os
import sys

from peers import Checker, Mesh, edge_key, face_key, import_peers, point, run_dump

gmsh, meshio = import_peers()
_, dump, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
check = Checker()


def build_gmsh_model():
    geo = gmsh.model.geo
    h = 0.3
    p = [geo.addPoint(x, y, 0, h) for x, y in [(0, 0), (1.5, 0), (3, 0), (3, 2), (1.5, 2), (0, 2)]]
    bottom_left, bottom_right = geo.addLine(p[0], p[1]), geo.addLine(p[1], p[2])
    right, top_right = geo.addLine(p[2], p[3]), geo.addLine(p[3], p[4])
    top_left, left = geo.addLine(p[4], p[5]), geo.addLine(p[5], p[0])
    middle = geo.addLine(p[1], p[4])
    s1 = geo.addPlaneSurface([geo.addCurveLoop([bottom_left, middle, top_left, left])])
    s2 = geo.addPlaneSurface([geo.addCurveLoop([bottom_right, right, top_right, -middle])])
    geo.synchronize()
    gmsh.model.mesh.setRecombine(2, s2)
    gmsh.model.addPhysicalGroup(2, [s1], 1)
    gmsh.model.addPhysicalGroup(2, [s2], 2)
    gmsh.model.addPhysicalGroup(1, [bottom_left, bottom_right], 5)
    gmsh.model.setPhysicalName(1, 5, "bottom")
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.model.mesh.generate(2)


def gmsh_reference():
    """The mesh as gmsh's API reports it: elements of each physical group, and the nodes they use."""
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xyz = {int(t): (coords[3 * k], coords[3 * k + 1]) for k, t in enumerate(tags)}
    m = Mesh()
    used = set()
    for dim, physical in gmsh.model.getPhysicalGroups():
        for entity in gmsh.model.getEntitiesForPhysicalGroup(dim, physical):
            types, _, node_tags = gmsh.model.mesh.getElements(dim, entity)
            for t, nodes in zip(types, node_tags):
                n = gmsh.model.mesh.getElementProperties(t)[3]
                for e in range(len(nodes) // n):
                    corner_tags = [int(nodes[n * e + k]) for k in range(n)]
                    used.update(corner_tags)
                    corners = [xyz[c] for c in corner_tags]
                    if dim == 2:
                        (m.triangles if n == 3 else m.quads).append((face_key(corners), physical))
                    else:
                        m.edges.append((edge_key(*corners), physical))
    m.vertices = [point(xyz[t]) for t in used]
    return m


def meshio_reference(mesh, regions=True, edges=True, quads=True):
    """A meshio mesh as geometry; vertices are those the kept cells use (our reader drops the others)."""
    m = Mesh()
    used = set()
    for block_index, block in enumerate(mesh.cells):
        physical = mesh.cell_data.get("gmsh:physical")
        for c, cell in enumerate(block.data):
            region = int(physical[block_index][c]) if regions and physical else None
            corners = [mesh.points[v][:2] for v in cell]
            if block.type == "triangle" or (block.type == "quad" and quads):
                used.update(int(v) for v in cell)
                (m.triangles if block.type == "triangle" else m.quads).append((face_key(corners), region))
            elif block.type == "line" and edges:
                used.update(int(v) for v in cell)
                m.edges.append((edge_key(*corners), int(physical[block_index][c])))
    m.vertices = [point(mesh.points[v][:2]) for v in used]
    return m


def without(mesh, regions=False, edges=False):
    """A copy of a reference without regions (None) and/or tagged edges."""
    m = Mesh()
    m.vertices = mesh.vertices
    m.triangles = [(k, r if regions else None) for k, r in mesh.triangles]
    m.quads = [(k, r if regions else None) for k, r in mesh.quads]
    m.edges = mesh.edges if edges else []
    return m


def ours(path):
    try:
        return run_dump(dump, path)
    except RuntimeError as e:
        check.failures.append(str(e))
        check.checks += 1
        return None, []


# ---- gmsh writes ----
gmsh.initialize(readConfigFiles=False)
gmsh.option.setNumber("General.Terminal", 0)
gmsh.option.setNumber("General.NumThreads", 1)
gmsh.model.add("interop")
build_gmsh_model()
reference = gmsh_reference()
check.equal("gmsh made both triangles and quads", (len(reference.triangles) > 0, len(reference.quads) > 0),
            (True, True))
gmsh_files = {}
for version in (4.1, 2.2):
    for binary in (0, 1):
        path = os.path.join(work, f"gmsh_{version}_{'binary' if binary else 'ascii'}.msh")
        gmsh.option.setNumber("Mesh.MshFileVersion", version)
        gmsh.option.setNumber("Mesh.Binary", binary)
        gmsh.write(path)
        gmsh_files[path] = True
for binary in (0, 1):
    path = os.path.join(work, f"gmsh_{'binary' if binary else 'ascii'}.vtk")
    gmsh.option.setNumber("Mesh.Binary", binary)
    gmsh.write(path)
    gmsh_files[path] = False  # gmsh's .vtk holds no physical tags
stl_files = []
for binary in (0, 1):  # STL holds triangles only, in single precision: compared with meshio's reading below
    path = os.path.join(work, f"gmsh_{'binary' if binary else 'ascii'}.stl")
    gmsh.option.setNumber("Mesh.Binary", binary)
    gmsh.write(path)
    stl_files.append(path)
gmsh.finalize()

for path, has_tags in gmsh_files.items():
    got, _ = ours(path)
    if got:
        want = reference if has_tags else without(reference)
        check.compare(f"ours reads gmsh's {os.path.basename(path)}", got, want, regions=has_tags, edges=has_tags)

# ---- meshio writes ----
base = meshio.read(os.path.join(work, "gmsh_4.1_ascii.msh"))
check.equal("meshio agrees with gmsh's API", sorted(meshio_reference(base).triangles),
            sorted(reference.triangles))
faces_only = meshio.Mesh(base.points, [b for b in base.cells if b.type in ("triangle", "quad")])
triangles_only = meshio.Mesh(base.points, [b for b in base.cells if b.type == "triangle"])
meshio_files = [
    ("meshio_41_ascii.msh", dict(file_format="gmsh", binary=False), dict()),
    ("meshio_41_binary.msh", dict(file_format="gmsh", binary=True), dict()),
    ("meshio_22_ascii.msh", dict(file_format="gmsh22", binary=False), dict()),
    ("meshio_22_binary.msh", dict(file_format="gmsh22", binary=True), dict()),
    ("meshio_51_ascii.vtk", dict(file_format="vtk", binary=False), dict(edges=False)),
    ("meshio_51_binary.vtk", dict(file_format="vtk", binary=True), dict(edges=False)),
    ("meshio_42_ascii.vtk", dict(file_format="vtk42", binary=False), dict(edges=False)),
    ("meshio_42_binary.vtk", dict(file_format="vtk42", binary=True), dict(edges=False)),
    ("meshio.obj", dict(file_format="obj", mesh=faces_only), dict(regions=False, edges=False)),
    ("meshio.off", dict(file_format="off", mesh=triangles_only), dict(regions=False, edges=False, quads=False)),
]
for name, write_args, kept in meshio_files:
    path = os.path.join(work, name)
    if write_args["file_format"] == "vtk42":  # meshio 5 writes the 5.1 layout by default; 4.2 is its other writer
        from meshio.vtk import _vtk_42
        _vtk_42.write(path, base, binary=write_args["binary"])
    else:
        written = write_args.pop("mesh", base)
        meshio.write(path, written, **write_args)
    got, _ = ours(path)
    if got:
        check.compare(f"ours reads meshio's {name}", got, meshio_reference(base, **kept),
                      regions=kept.get("regions", True), edges=kept.get("edges", True))

# ---- STL: gmsh's (quads written as two triangles) and meshio's, against meshio's reading of the same file ----
for binary in (False, True):
    path = os.path.join(work, f"meshio_{'binary' if binary else 'ascii'}.stl")
    meshio.write(path, triangles_only, file_format="stl", binary=binary)
    stl_files.append(path)
for path in stl_files:
    got, notes = ours(path)
    if got:
        theirs = meshio.read(path)
        check.compare(f"ours reads {os.path.basename(path)}", got,
                      meshio_reference(theirs, regions=False, edges=False), regions=False, edges=False)
        corners = 3 * sum(len(b.data) for b in theirs.cells if b.type == "triangle")
        check.equal(f"ours welds {os.path.basename(path)}", any(
            n.startswith(f"welded {corners} facet corners into {len(got.vertices)} vertices") for n in notes), True)

# ---- analysis results: gmsh views written as $NodeData (a vector) and $ElementData (a 9-component tensor) ----
gmsh.initialize(readConfigFiles=False)
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.add("results")
gmsh.model.occ.addRectangle(0, 0, 0, 2, 1)
gmsh.model.occ.synchronize()
gmsh.option.setNumber("Mesh.MeshSizeMax", 0.25)
gmsh.model.mesh.generate(2)
node_tags, node_xyz, _ = gmsh.model.mesh.getNodes()
node_at = {int(t): (node_xyz[3 * k], node_xyz[3 * k + 1]) for k, t in enumerate(node_tags)}
types, element_tags, element_nodes = gmsh.model.mesh.getElements(2)
triangle_tags = [int(t) for t in element_tags[list(types).index(2)]]
triangle_nodes = element_nodes[list(types).index(2)]
centroid = {t: tuple(sum(node_at[int(triangle_nodes[3 * e + k])][c] for k in range(3)) / 3 for c in (0, 1))
            for e, t in enumerate(triangle_tags)}


def displacement(x, y):
    return [x + 2 * y, x * y, 1.0]


def stress(x, y):
    return [x, y, 0.0, y, 2.0, 0.0, 0.0, 0.0, 1.0]


views = [gmsh.view.add("displacement"), gmsh.view.add("stress")]
gmsh.view.addModelData(views[0], 0, "results", "NodeData", list(node_at), [displacement(*p) for p in node_at.values()])
gmsh.view.addModelData(views[1], 0, "results", "ElementData", triangle_tags, [stress(*centroid[t]) for t in triangle_tags])
result_files = []
for binary in (0, 1):
    path = os.path.join(work, f"gmsh_results_{'binary' if binary else 'ascii'}.msh")
    gmsh.option.setNumber("Mesh.Binary", binary)
    gmsh.option.setNumber("PostProcessing.SaveMesh", 0)
    gmsh.write(path)
    for view in views:
        gmsh.view.write(view, path, append=True)
    result_files.append(path)
gmsh.finalize()
for path in result_files:
    got, _ = ours(path)
    if not got:
        continue
    name = os.path.basename(path)
    location, components, rows = got.arrays.get("displacement", (None, 0, []))
    check.equal(f"{name}: displacement is a 3-vector per vertex", (location, components, len(rows)),
                ("vertex", 3, len(got.coordinates)))
    check.equal(f"{name}: displacement values at our vertices", [[round(v, 9) for v in r] for r in rows],
                [[round(v, 9) for v in displacement(x, y)] for x, y, _ in got.coordinates])
    location, components, rows = got.arrays.get("stress", (None, 0, []))
    check.equal(f"{name}: stress is a 9-tensor per triangle", (location, components, len(rows)),
                ("triangle", 9, len(got.triangle_corners)))
    check.equal(f"{name}: stress values at our triangles", [[round(v, 9) for v in r] for r in rows],
                [[round(v, 9) for v in stress(sum(c[0] for c in t) / 3, sum(c[1] for c in t) / 3)]
                 for t in got.triangle_corners])

# ---- Triangle's .node/.ele, written here per https://www.cs.cmu.edu/~quake/triangle.node.html ----
triangles = [(cells, base.cell_data["gmsh:physical"][b]) for b, cells in enumerate(
    block.data for block in base.cells) if base.cells[b].type == "triangle"]
for first in (0, 1):
    stem = os.path.join(work, f"triangle_{first}based")
    with open(stem + ".node", "w") as f:
        f.write(f"# written by interop_read.py\n{len(base.points)} 2 1 1\n")
        for i, p in enumerate(base.points):
            f.write(f"{i + first} {p[0]!r} {p[1]!r} 0.5 {i % 2}\n")
    with open(stem + ".ele", "w") as f:
        count = sum(len(cells) for cells, _ in triangles)
        f.write(f"{count} 3 1\n\n")
        number = first
        for cells, regions in triangles:
            for cell, region in zip(cells, regions):
                f.write(f"  {number}  {cell[0] + first} {cell[1] + first} {cell[2] + first}  {int(region)}  # t\n")
                number += 1
    for given in (".node", ".ele"):
        got, _ = ours(stem + given)
        if got:
            check.compare(f"ours reads {os.path.basename(stem + given)}", got,
                          meshio_reference(base, edges=False, quads=False), edges=False)

check.finish("interop_read")
