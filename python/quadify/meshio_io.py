"""convert_meshio: a meshio.Mesh in, a meshio.Mesh of quads (and leftover triangles) out, cell data kept.

meshio (Debian's python3-meshio) is imported only when this is called.
"""

import numpy as np

_IGNORED = {"vertex"}  # gmsh's corner points


def convert_meshio(mesh, client=None, *, region_key="gmsh:physical", **options):
    """Converts the triangles of a meshio.Mesh on a quadify server; returns a new meshio.Mesh.

    `client` is a quadify.Client or a target string (default: quadify.default_target()); `options` are
    Client.convert's (field, weight, pairing, all_quad, …). The triangle blocks are converted as one mesh; the
    points go as they are (x, y, or x, y, z with one z for all, which the output keeps).

    When the triangles carry cell data `region_key` (gmsh's physical surfaces, by default), it is sent as their
    regions, so triangles of different regions are never paired; line cells carrying it (physical curves) are
    sent as tagged edges and come back as a "line" block; "vertex" cells are left out. Any other cells (quads,
    volumes) are a ValueError, as for the CLI: conversion takes triangles only.

    The output has a "quad" block, a "triangle" block for leftover triangles and a "line" block for the tagged
    edges, each only when not empty. Every cell data array of the triangles is carried to the elements made
    from them (a quad takes the value of its first source triangle; the two differ only for data that is not
    the regions); a line takes the values of the first input line with the same tag. Point data is kept when
    the output has the input's vertices (no all_quad split, which adds vertices). The result's
    ConvertResult (metrics, warnings, element sources) is the returned mesh's `quadify` attribute."""
    import meshio

    from .client import Client

    triangle_blocks = [i for i, block in enumerate(mesh.cells) if block.type == "triangle"]
    line_blocks = [i for i, block in enumerate(mesh.cells) if block.type == "line"]
    others = {}
    for block in mesh.cells:
        if block.type not in {"triangle", "line"} | _IGNORED:
            others[block.type] = others.get(block.type, 0) + len(block.data)
    if others:
        counts = ", ".join(f"{count} {cell_type}" for cell_type, count in others.items())
        raise ValueError(f"convert_meshio: the mesh has {counts} cells; conversion takes triangles only")
    if not triangle_blocks:
        raise ValueError("convert_meshio: the mesh has no triangle cells")

    def joined(key, blocks):
        return np.concatenate([np.asarray(mesh.cell_data[key][i]) for i in blocks])

    triangles = np.concatenate([mesh.cells[i].data for i in triangle_blocks])
    regions = joined(region_key, triangle_blocks).ravel() if region_key in mesh.cell_data else None
    tagged_edges = tags = None
    if regions is not None and line_blocks:
        tagged_edges = np.concatenate([mesh.cells[i].data for i in line_blocks])
        tags = joined(region_key, line_blocks).ravel()

    owned = not hasattr(client, "convert")
    client = Client(client) if owned else client
    try:
        result = client.convert(mesh.points, triangles, regions=regions, tagged_edges=tagged_edges,
                                tagged_edge_tags=tags, **options)
    finally:
        if owned:
            client.close()

    cells, cell_data = [], {key: [] for key in mesh.cell_data}
    triangle_data = {key: joined(key, triangle_blocks) for key in mesh.cell_data}
    for cell_type, data, sources in (("quad", result.quads, result.quad_sources[:, 0]),
                                     ("triangle", result.triangles, result.triangle_sources)):
        if len(data):
            cells.append((cell_type, data))
            for key in mesh.cell_data:
                cell_data[key].append(triangle_data[key][sources])
    if tagged_edges is not None and len(result.tagged_edges):
        cells.append(("line", result.tagged_edges))
        for key in mesh.cell_data:
            cell_data[key].append(_by_tag(tags, joined(key, line_blocks), result.tagged_edge_tags))

    point_data = mesh.point_data if len(result.vertices) == len(mesh.points) else {}
    out = meshio.Mesh(result.vertices, cells, point_data=dict(point_data), cell_data=cell_data,
                      field_data=dict(mesh.field_data))
    out.quadify = result
    return out


def _by_tag(input_tags, input_values, output_tags):
    """For each output tag, the value of the first input line with that tag."""
    unique_tags, first = np.unique(input_tags, return_index=True)
    return input_values[first[np.searchsorted(unique_tags, output_tags)]]
