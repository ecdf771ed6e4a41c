// Figure 2: quad-dominant to all-quad, each quad into four and each triangle into three.
#pragma once

#include "quadify/mesh.hpp"

namespace quadify {

// New vertices: one midpoint per edge (shared by both neighbours, so no hanging nodes), then one
// centroid per element. Sources, regions and tagged edges (as two halves) carry over.
// With `surface` (the input of a mesh off the plane, which the sources name): a quad's centre is the point of its
// source triangles nearest to its corners' mean, so that every new vertex lies on the input surface (midpoints of
// the sides lie on input edges already, a leftover triangle's centroid on it).
// Runs on up to `threads` threads (0: all cores); the result does not depend on it.
QuadMesh split_to_all_quads(const QuadMesh& mesh, const TriMesh* surface = nullptr, int threads = 0);

}  // namespace quadify
