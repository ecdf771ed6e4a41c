#include "quadify/field/boundary.hpp"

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

}  // namespace quadify
