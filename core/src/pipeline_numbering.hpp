// Internal: which numbering the pipeline converts a planar mesh in. Every stage gives the same result in the input's
// numbering as in spatial order (spatial_order.hpp); what differs is the time they take.
#pragma once

#include "quadify/pipeline.hpp"

namespace quadify::detail {

enum class Numbering {
  kBySize,   // convert()'s: spatial order from kMinTrianglesInSpatialOrder triangles (spatial_order.hpp), else the
             // input's
  kSpatial,  // spatial order whenever the mesh allows it (planar, can_order, no attached field)
  kInput,    // the input's
};

// convert() in the numbering asked for (tests compare them).
ConvertResult convert_numbered(TriMesh mesh, const ConvertOptions& options, const RunControl& control,
                               Numbering numbering);

}  // namespace quadify::detail
