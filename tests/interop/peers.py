"""Shared helpers for the interop scripts: peer imports, running our helpers, comparing meshes by geometry.

Meshes are compared by coordinates, not indices, since each tool numbers nodes its own way: a face is the
cyclic sequence of its corner coordinates (rotated to start at the smallest, so orientation still counts),
an edge the unordered pair of its end coordinates.
"""
import subprocess
import sys

SKIP = 77


def import_peers():
    try:
        import gmsh  # noqa: F401
        import meshio  # noqa: F401
    except ImportError as e:
        print(f"skipping: peer module missing ({e}); install python3-gmsh and python3-meshio", file=sys.stderr)
        sys.exit(SKIP)
    return gmsh, meshio


def point(p):
    """A vertex as a comparable key: x, y and z (0 for a 2D point), rounded to 1e-9."""
    z = p[2] if len(p) > 2 else 0.0
    return (round(float(p[0]), 9) + 0.0, round(float(p[1]), 9) + 0.0, round(float(z), 9) + 0.0)


def face_key(corners):
    corners = [point(c) for c in corners]
    k = corners.index(min(corners))
    return tuple(corners[k:] + corners[:k])


def edge_key(a, b):
    return tuple(sorted([point(a), point(b)]))


class Mesh:
    """A mesh as geometry: vertex coordinates, faces (key -> region or None), tagged edges (key -> tag)."""

    def __init__(self):
        self.vertices = []
        self.triangles = []  # (face key, region or None)
        self.quads = []
        self.edges = []  # (edge key, tag)
        self.coordinates = []  # our reader's vertices in its order (run_dump only)
        self.triangle_corners = []  # per triangle, its corners' coordinates, in our order (run_dump only)
        self.arrays = {}  # name -> (location, components, rows) from our reader (run_dump only)


def run_dump(dump, path):
    """Reads `path` with our reader (the interop_mesh_dump helper); returns (Mesh, notes) or raises."""
    out = subprocess.run([dump, str(path)], capture_output=True, text=True, timeout=60)
    if out.returncode != 0:
        raise RuntimeError(f"our reader failed on {path}: {out.stdout.strip()} {out.stderr.strip()}")
    lines = out.stdout.splitlines()
    pos = 0

    def header(word):
        nonlocal pos
        parts = lines[pos].split()
        assert parts[0] == word, f"dump: expected {word}, found {lines[pos]!r}"
        pos += 1
        return [int(p) for p in parts[1::2]] if len(parts) > 2 else [int(parts[1])]

    m = Mesh()
    (m.dimension,) = header("dimension")
    (n,) = header("vertices")
    xy = [tuple(float(v) for v in lines[pos + i].split()) for i in range(n)]
    pos += n
    m.vertices = [point(p) for p in xy]
    m.coordinates = xy
    for kind, size, faces in (("triangles", 3, m.triangles), ("quads", 4, m.quads)):
        count, has_regions = header(kind)
        for i in range(count):
            values = [int(v) for v in lines[pos + i].split()]
            faces.append((face_key([xy[v] for v in values[:size]]), values[size] if has_regions else None))
            if kind == "triangles":
                m.triangle_corners.append([xy[v] for v in values[:3]])
        pos += count
    (count,) = header("tagged_edges")
    for i in range(count):
        a, b, tag = (int(v) for v in lines[pos + i].split())
        m.edges.append((edge_key(xy[a], xy[b]), tag))
    pos += count
    (count,) = header("notes")
    notes = lines[pos:pos + count]
    pos += count
    if pos < len(lines):
        (count,) = header("arrays")
        for _ in range(count):
            name, location, components, rows = lines[pos].rsplit(" ", 3)
            rows = int(rows)
            m.arrays[name] = (location, int(components),
                              [[float(v) for v in lines[pos + 1 + r].split()] for r in range(rows)])
            pos += 1 + rows
    return m, notes


class Checker:
    def __init__(self):
        self.failures = []
        self.checks = 0

    def equal(self, what, ours, theirs):
        self.checks += 1
        if ours != theirs:
            self.failures.append(f"{what}: ours {short(ours)} != peer {short(theirs)}")

    def compare(self, what, ours, peer, regions=True, edges=True):
        """Compares our reading with the peer's; regions/edges only where the format carries them."""
        self.equal(f"{what}: vertex count", len(ours.vertices), len(peer.vertices))
        self.equal(f"{what}: vertex coordinates", sorted(ours.vertices), sorted(peer.vertices))
        for kind in ("triangles", "quads"):
            mine, theirs = getattr(ours, kind), getattr(peer, kind)
            self.equal(f"{what}: {kind} count", len(mine), len(theirs))
            self.equal(f"{what}: {kind} corners", sorted(k for k, _ in mine), sorted(k for k, _ in theirs))
            if regions:
                self.equal(f"{what}: {kind} regions", sorted(mine, key=str), sorted(theirs, key=str))
        if edges:
            self.equal(f"{what}: tagged edges", sorted(ours.edges), sorted(peer.edges))

    def finish(self, name):
        for f in self.failures:
            print("FAIL", f)
        print(f"{name}: {self.checks - len(self.failures)}/{self.checks} checks passed")
        sys.exit(1 if self.failures else 0)


def short(value):
    text = repr(value)
    return text if len(text) < 300 else text[:300] + "..."
