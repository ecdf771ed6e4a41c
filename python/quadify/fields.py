"""Direction fields for Client.convert: one small class per kind of the proto's Field.source.

A field can also be given as a dict with a "kind" key and the class's arguments ({"kind": "uniform",
"degrees": 30}), or as one of the CLI's specs that need no file: "boundary", "boundary:idw", "boundary:laplace",
"uniform:DEG".
"""

import math
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from . import _wire
from ._proto import quadify_pb2 as pb

_BOUNDARY_METHODS = {
    None: pb.BoundaryField.METHOD_UNSPECIFIED,
    "idw": pb.BoundaryField.METHOD_IDW,
    "laplace": pb.BoundaryField.METHOD_LAPLACE,
}


@dataclass(frozen=True)
class Boundary:
    """Aligned with the domain boundary: method None (the server's recommendation), "idw" (§4.4: one sample per
    boundary edge, eq. 9) or "laplace" (a harmonic cross field held to the boundary tangents)."""

    method: Optional[str] = None

    def to_proto(self, points):
        field = pb.Field()
        field.boundary.method = _choice("boundary method", self.method, _BOUNDARY_METHODS)
        return field


@dataclass(frozen=True)
class Uniform:
    """One direction everywhere, `degrees` counter-clockwise from +x. Sent as a 2 × 2 grid over the mesh's
    bounding box (with a 1 % margin), exactly as the CLI sends uniform:DEG."""

    degrees: float

    def to_proto(self, points):
        radians = math.radians(float(self.degrees))
        direction = (math.cos(radians), math.sin(radians))
        low, high = _padded_box(points)
        return Grid(origin=low, spacing=high - low, directions=np.tile(direction, (2, 2, 1))).to_proto(points)


@dataclass(frozen=True)
class Samples:
    """Sparse samples averaged onto a grid by eq. 9: `points` and `directions` are (S, 2) arrays; at most
    `max_per_cell` samples per grid cell are used (0: all)."""

    points: Any
    directions: Any
    max_per_cell: int = 0

    def to_proto(self, points):
        sample_points = _pairs("samples points", self.points)
        directions = _pairs("samples directions", self.directions)
        if len(sample_points) != len(directions):
            raise ValueError(f"samples: {len(sample_points)} points but {len(directions)} directions")
        field = pb.Field()
        samples = field.samples
        samples.max_samples_per_cell = int(self.max_per_cell)
        _set_array(samples, "points", sample_points)
        _set_array(samples, "directions", directions)
        return field


@dataclass(frozen=True)
class Grid:
    """A full grid of directions, interpolated bilinearly (eq. 5): point (i, j) sits at origin + (i·spacing[0],
    j·spacing[1]) and has direction directions[j, i] (an (ny, nx, 2) array, ny and nx at least 2)."""

    origin: Any
    spacing: Any
    directions: Any

    def to_proto(self, points):
        directions = np.asarray(self.directions, dtype=np.float64)
        if directions.ndim != 3 or directions.shape[2] != 2:
            raise ValueError(f"grid directions must be an (ny, nx, 2) array, got shape {directions.shape}")
        origin, spacing = _pair("grid origin", self.origin), _pair("grid spacing", self.spacing)
        field = pb.Field()
        grid = field.grid
        grid.origin_x, grid.origin_y = origin
        grid.spacing_x, grid.spacing_y = spacing
        grid.ny, grid.nx = directions.shape[0], directions.shape[1]
        _set_array(grid, "directions", directions)
        return field


_KINDS = {"boundary": Boundary, "uniform": Uniform, "samples": Samples, "grid": Grid}


def field_proto(field, points):
    """The proto Field (source only) for a field object, dict, spec string or None (the boundary field)."""
    if field is None:
        field = Boundary()
    elif isinstance(field, str):
        field = _from_spec(field)
    elif isinstance(field, dict):
        arguments = dict(field)
        kind = arguments.pop("kind", None)
        if kind not in _KINDS:
            raise ValueError(f"field dict needs 'kind' one of {', '.join(_KINDS)}; got {kind!r}")
        field = _KINDS[kind](**arguments)
    if not hasattr(field, "to_proto"):
        raise TypeError(f"field must be quadify.Boundary, Uniform, Samples, Grid, a dict or a spec string; "
                        f"got {type(field).__name__}")
    return field.to_proto(points)


def _from_spec(spec):
    name, _, argument = spec.partition(":")
    if name == "boundary":
        return Boundary(argument or None)
    if name == "uniform" and argument:
        try:
            return Uniform(float(argument))
        except ValueError:
            pass
    raise ValueError(f"field spec must be boundary, boundary:idw, boundary:laplace or uniform:DEG; got {spec!r} "
                     "(samples and grids are given as quadify.Samples and quadify.Grid)")


def _choice(what, value, table):
    if value not in table:
        names = ", ".join(repr(k) for k in table)
        raise ValueError(f"{what} must be one of {names}; got {value!r}")
    return table[value]


def _padded_box(points):
    """The bounding box of the finite points, widened by 1 % of its diagonal (the CLI's analytic_grid)."""
    xy = np.asarray(points, dtype=np.float64).reshape(len(points), -1)[:, :2]
    if not np.isfinite(xy).all():
        xy = xy[np.isfinite(xy).all(axis=1)]
    low, high = (xy.min(axis=0), xy.max(axis=0)) if len(xy) else (np.zeros(2), np.zeros(2))
    diagonal = max(float(np.hypot(*(high - low))), 1e-9 * max(1.0, float(np.abs(high).max())))
    margin = 0.01 * diagonal + 1e-12
    return low - margin, high + margin


def _pairs(what, values):
    array = np.asarray(values, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"{what} must be an (N, 2) array, got shape {array.shape}")
    return array


def _pair(what, value):
    array = np.asarray(value, dtype=np.float64).ravel()
    if array.shape != (2,):
        raise ValueError(f"{what} must be two numbers, got {value!r}")
    return float(array[0]), float(array[1])


def _set_array(message, name, values):
    """Appends `values` to the packed repeated field `name` of `message`, in one parse instead of a Python loop."""
    message.MergeFromString(_wire.packed_record(message.DESCRIPTOR.fields_by_name[name], values))
