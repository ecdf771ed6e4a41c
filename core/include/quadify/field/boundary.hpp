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
// runs it. Appended to `points` and `directions`. On up to `threads` threads (0: all cores). `features`: as for
// surface_constraint_edges.
void surface_boundary_samples(const TriMesh& mesh, const TriAdjacency& adjacency, double max_dihedral_deg,
                              std::vector<Point3>& points, std::vector<Point3>& directions, int threads = 1,
                              const std::vector<uint8_t>* features = nullptr);

// Which edges of the topology constrain a surface field: boundary edges (one triangle) and feature edges (two
// triangles whose normals differ by more than max_dihedral_deg). One flag per edge. On up to `threads` threads.
// `features`: the feature edges' flags (feature_edge_flags of this topology and max_dihedral_deg) if the caller has
// them, else (null) computed here.
std::vector<uint8_t> surface_constraint_edges(const TriMesh& mesh, const EdgeTopology& topology,
                                              double max_dihedral_deg, int threads = 1,
                                              const std::vector<uint8_t>* features = nullptr);

}  // namespace quadify
