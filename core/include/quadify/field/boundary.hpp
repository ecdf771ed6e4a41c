// The boundary-aligned field of §4.4: samples along the domain boundary (and, on a surface, its feature edges),
// averaged by eq. 9.
#pragma once

#include <array>
#include <vector>

#include "quadify/field/direction_field.hpp"
#include "quadify/mesh.hpp"

namespace quadify {

// §4.4: one sample at the midpoint of each boundary edge, along the edge's tangent.
FieldSamples boundary_samples(const TriMesh& mesh, const TriAdjacency& adjacency);

// §4.4 on a surface: one sample at the midpoint of each boundary edge and of each feature edge (an interior edge
// whose two triangles' normals differ by more than max_dihedral_deg), along the edge as its first triangle
// runs it. Appended to `points` and `directions`. On up to `threads` threads (0: all cores).
void surface_boundary_samples(const TriMesh& mesh, const TriAdjacency& adjacency, double max_dihedral_deg,
                              std::vector<Point3>& points, std::vector<Point3>& directions, int threads = 1);

// Which edges of the topology constrain a surface field: boundary edges (one triangle) and feature edges (two
// triangles whose normals differ by more than max_dihedral_deg). One flag per edge. On up to `threads` threads.
std::vector<uint8_t> surface_constraint_edges(const TriMesh& mesh, const EdgeTopology& topology,
                                              double max_dihedral_deg, int threads = 1);

}  // namespace quadify
