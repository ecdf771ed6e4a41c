#include "quadify/surface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace quadify {

TangentFrame frame_of_plane(const Point3& origin, const Point3& normal, const Point3& along) {
  TangentFrame f;
  f.is_xy = false;
  f.origin = origin;
  f.n = normal;
  Point3 e1 = along - along.dot(normal) * normal;
  if (!(e1.norm() > 1e-12 * along.norm())) {
    Eigen::Index axis = 0;
    normal.cwiseAbs().minCoeff(&axis);
    e1 = Point3::Unit(axis) - normal[axis] * normal;
  }
  f.e1 = e1.normalized();
  f.e2 = normal.cross(f.e1);
  return f;
}

TangentFrame tangent_frame(const Point3& normal) {
  const bool nearest_x = std::abs(normal.x()) > std::abs(normal.y()) && std::abs(normal.x()) > std::abs(normal.z());
  return frame_of_plane(Point3::Zero(), normal, nearest_x ? Point3::UnitY() : Point3::UnitX());
}

Point3 triangle_normal(const Point3& a, const Point3& b, const Point3& c) {
  return polygon_normal(std::array<Point3, 3>{a, b, c});
}

// Corners at one z facing +z: the frame of the plane z = const itself (reads (x, y) exactly).
template <size_t N>
bool in_xy_plane_facing_up(const std::array<Point3, N>& p) {
  for (const Point3& c : p)
    if (c.z() != p[0].z()) return false;
  return polygon_normal(p).z() > 0;
}

TangentFrame triangle_frame(const Point3& a, const Point3& b, const Point3& c) {
  if (in_xy_plane_facing_up(std::array<Point3, 3>{a, b, c})) {
    TangentFrame f;
    f.origin = Point3(0, 0, a.z());
    return f;
  }
  return frame_of_plane(a, triangle_normal(a, b, c), b - a);
}

TangentFrame quad_frame(const std::array<Point3, 4>& q) {
  if (in_xy_plane_facing_up(q)) {
    TangentFrame f;
    f.origin = Point3(0, 0, q[0].z());
    return f;
  }
  return frame_of_plane((q[0] + q[1] + q[2] + q[3]) / 4, polygon_normal(q), q[1] - q[0]);
}

std::vector<Point3> triangle_normals(const TriMesh& mesh) {
  std::vector<Point3> normals(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    normals[t] = triangle_normal(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
  }
  return normals;
}

std::vector<Point3> vertex_normals(const TriMesh& mesh) {
  std::vector<Point3> sum(mesh.vertices.size(), Point3::Zero());
  for (const auto& tri : mesh.triangles) {
    const Point3& a = mesh.vertices[tri[0]];
    const Point3 twice_area_normal = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    for (Index v : tri) sum[v] += twice_area_normal;
  }
  for (Point3& n : sum) {
    const double length = n.norm();
    n = length > 0 ? Point3(n / length) : Point3::Zero();
  }
  return sum;
}

std::vector<TaggedEdge> feature_edges(const TriAdjacency& adjacency, const std::vector<Point3>& normals,
                                      double max_dihedral_deg) {
  const EdgeTopology& topology = adjacency.topology;
  std::vector<TaggedEdge> features;
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const auto [f0, f1] = topology.edge_faces[e];
    if (topology.edge_face_count[e] != 2 || f1 == kNone) continue;
    if (angle_between_deg(normals[f0], normals[f1]) > max_dihedral_deg)
      features.push_back({topology.edges[e][0], topology.edges[e][1], kFeatureEdgeTag});
  }
  return features;
}

bool is_planar(const std::vector<Point3>& vertices) {
  return std::all_of(vertices.begin(), vertices.end(), [&](const Point3& p) { return p.z() == vertices[0].z(); });
}

Point3 rotate_onto(const Point3& v, const Point3& from, const Point3& to) {
  const Point3 a = from.dot(to) < 0 ? Point3(-from) : from;  // a plane's normal has either sign
  const Point3 w = a.cross(to);                              // sin θ times the axis
  if (w.squaredNorm() == 0) return v;
  // Rodrigues with cos θ = a · to ≥ 0: R v = v + w × v + w × (w × v) / (1 + cos θ).
  return v + w.cross(v) + w.cross(w.cross(v)) / (1 + a.dot(to));
}

double angle_between_deg(const Point3& n0, const Point3& n1) {
  // atan2 of |n0 × n1| and n0 · n1: accurate at small angles, where acos of the dot product is not.
  return std::atan2(n0.cross(n1).norm(), n0.dot(n1)) * 180 / std::numbers::pi;
}

}  // namespace quadify
