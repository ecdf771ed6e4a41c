"""quadify: convert triangle meshes to quad meshes on a quadify server, from numpy arrays.

    import quadify
    client = quadify.Client("127.0.0.1:50051")
    result = client.convert(points, triangles, field=quadify.Uniform(30), pairing="repair")

See Client.convert for the options, ConvertResult for what comes back, and convert_meshio for meshio meshes.
"""

import pkgutil

# The generated stubs (quadify._proto) are written by the build into build/python/quadify, beside this folder
# rather than in it: with both build/python and python on sys.path, this package spans the two.
__path__ = pkgutil.extend_path(__path__, __name__)

try:
    from ._proto import quadify_pb2 as _pb  # noqa: F401
except ImportError as error:  # pragma: no cover - a setup problem, not a code path
    raise ImportError(
        "quadify's generated protobuf modules are missing: build the project (cmake --build build) and put "
        "build/python on PYTHONPATH beside python/") from error

from .client import (BatchItem, Client, ConvertResult, DEFAULT_TARGET, MAX_ATTEMPTS, Retriangulated, default_target,
                     service_config, shuffled_target)
from .errors import ConversionError, Fault
from .fields import Boundary, Grid, Samples, Uniform
from .meshio_io import convert_meshio

__all__ = [
    "BatchItem", "Boundary", "Client", "ConversionError", "ConvertResult", "DEFAULT_TARGET", "Fault", "Grid",
    "MAX_ATTEMPTS", "Retriangulated", "Samples", "Uniform", "convert_meshio", "default_target", "service_config",
    "shuffled_target",
]
