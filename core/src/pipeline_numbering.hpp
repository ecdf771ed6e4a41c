// Internal: which numbering the pipeline converts a planar mesh in. Every stage gives the same result in the input's
// numbering as in spatial order (spatial_order.hpp); what differs is the time they take.
#pragma once

#include <cstddef>

#include "quadify/pipeline.hpp"

namespace quadify::detail {

// From this many triangles convert() runs a planar mesh in spatial order. Below, the mesh fits in the caches
// whatever its numbering, and ordering it and putting the result back cost more than the order saves: on a gmsh
// square of 2k triangles in gmsh's numbering, 17 % of the conversion's CPU, 6 % at 8k, 4 % at 33k, while at 132k
// the order saves 4 % (docs/PERFORMANCE.md, small12d).
constexpr size_t kMinTrianglesInSpatialOrder = size_t{1} << 15;

enum class Numbering {
  kBySize,   // convert()'s: spatial order from kMinTrianglesInSpatialOrder triangles, else the input's
  kSpatial,  // spatial order whenever the mesh allows it (planar, can_order, no attached field)
  kInput,    // the input's
};

// convert() in the numbering asked for (tests compare them).
ConvertResult convert_numbered(TriMesh mesh, const ConvertOptions& options, const RunControl& control,
                               Numbering numbering);

}  // namespace quadify::detail
