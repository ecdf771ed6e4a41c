#include "quadify/field/boundary.hpp"

#include "quadify/surface.hpp"

namespace quadify {
FieldSamples boundary_samples(const TriMesh& mesh, const TriAdjacency& adjacency) {
  FieldSamples samples;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (adjacency.topology.edge_face_count[adjacency.topology.edge_of(t, k)] != 1) continue;
      const Point2 a = xy(mesh.vertices[mesh.triangles[t][k]]);
      const Point2 b = xy(mesh.vertices[mesh.triangles[t][(k + 1) % 3]]);
      samples.points.push_back((a + b) / 2);
      samples.directions.push_back((b - a).normalized());
    }
  }
  return samples;
}

std::vector<uint8_t> surface_constraint_edges(const TriMesh& mesh, const EdgeTopology& topology,
                                              double max_dihedral_deg, int threads,
                                              const std::vector<uint8_t>* features) {
  std::vector<uint8_t> constrained =
      features != nullptr ? *features
                          : feature_edge_flags(topology, triangle_normals(mesh, threads), max_dihedral_deg, threads);
  for (size_t e = 0; e < topology.edges.size(); ++e) constrained[e] |= topology.edge_face_count[e] == 1;
  return constrained;
}

void surface_boundary_samples(const TriMesh& mesh, const TriAdjacency& adjacency, double max_dihedral_deg,
                              std::vector<Point3>& points, std::vector<Point3>& directions, int threads,
                              const std::vector<uint8_t>* features) {
  const std::vector<Point3>& vertices = mesh.vertices;
  const std::vector<std::array<Index, 3>>& triangles = mesh.triangles;
  const EdgeTopology& topology = adjacency.topology;
  const std::vector<uint8_t> constrained =
      surface_constraint_edges(mesh, topology, max_dihedral_deg, threads, features);
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int32_t e = topology.edge_of(t, k);
      if (!constrained[e] || topology.edge_faces[e][0] != static_cast<int32_t>(t)) continue;  // once per edge
      const Point3& a = vertices[triangles[t][k]];
      const Point3& b = vertices[triangles[t][(k + 1) % 3]];
      points.push_back((a + b) / 2);
      directions.push_back((b - a).normalized());
    }
  }
}

}  // namespace quadify
