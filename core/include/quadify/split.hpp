// Figure 2: quad-dominant to all-quad, each quad into four and each triangle into three.
#pragma once

#include "quadify/mesh.hpp"

namespace quadify {

// New vertices: one midpoint per edge (shared by both neighbours, so no hanging nodes), then one
// centroid per element. Sources, regions and tagged edges (as two halves) carry over.
QuadMesh split_to_all_quads(const QuadMesh& mesh);

}  // namespace quadify
