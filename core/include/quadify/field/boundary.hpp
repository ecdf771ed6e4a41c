// The boundary-aligned field of §4.4: samples along the domain boundary, averaged by eq. 9.
#pragma once

#include "quadify/field/direction_field.hpp"
#include "quadify/mesh.hpp"

namespace quadify {

// §4.4: one sample at the midpoint of each boundary edge, along the edge's tangent.
FieldSamples boundary_samples(const TriMesh& mesh, const TriAdjacency& adjacency);

}  // namespace quadify
