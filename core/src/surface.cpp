#include "quadify/surface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "parallel.hpp"

namespace quadify {

TangentFrame frame_of_plane(const Point3& origin, const Point3& normal, const Point3& along) {
  TangentFrame f;
  f.is_xy = false;
  f.origin = origin;
  f.n = normal;
  Point3 e1 = along - along.dot(normal) * normal;
  const double length2 = e1.squaredNorm();
  if (length2 > 1e-24 * along.squaredNorm()) {  // |e1| > 1e-12·|along|, without the square roots
    f.e1 = e1 / std::sqrt(length2);             // normalized(), its length computed once
  } else {
    Eigen::Index axis = 0;
    normal.cwiseAbs().minCoeff(&axis);
    f.e1 = (Point3::Unit(axis) - normal[axis] * normal).normalized();
  }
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

// Corners at one z: the frame of the plane z = const itself (reads (x, y) exactly) if their normal faces +z.
template <size_t N>
bool at_one_z(const std::array<Point3, N>& p) {
  for (const Point3& c : p)
    if (c.z() != p[0].z()) return false;
  return true;
}
template <size_t N>
bool in_xy_plane_facing_up(const std::array<Point3, N>& p) {
  return at_one_z(p) && polygon_normal(p).z() > 0;
}

// The xy frame at q's z for a quad in the plane facing +z (its Newell normal `normal`), else its best-fit frame.
TangentFrame quad_frame_with_normal(const std::array<Point3, 4>& q, const Point3& normal) {
  if (at_one_z(q) && normal.z() > 0) {
    TangentFrame f;
    f.origin = Point3(0, 0, q[0].z());
    return f;
  }
  return frame_of_plane((q[0] + q[1] + q[2] + q[3]) / 4, normal, q[1] - q[0]);
}

TangentFrame triangle_frame(const Point3& a, const Point3& b, const Point3& c) {
  if (in_xy_plane_facing_up(std::array<Point3, 3>{a, b, c})) {
    TangentFrame f;
    f.origin = Point3(0, 0, a.z());
    return f;
  }
  return frame_of_plane(a, triangle_normal(a, b, c), b - a);
}

QuadSplits quad_splits(const std::array<Point3, 4>& q) {
  QuadSplits s;
  for (int k = 0; k < 2; ++k) {  // along q0–q2, then along q1–q3
    const Point3 &a = q[k], &b = q[k + 1], &c = q[k + 2], &d = q[(k + 3) % 4];
    s.u[k] = (b - a).cross(c - a);
    s.v[k] = (c - a).cross(d - a);
  }
  return s;
}

Point3 polygon_normal(const std::array<Point3, 4>& q, const QuadSplits& splits) {
  // polygon_normal<4>'s terms are (q1 − q0) × (q2 − q0) = u[0] and (q2 − q0) × (q3 − q0) = v[0], the same expressions
  // (Eigen's cross is its scalar formula), summed from +0 as it sums them; the same finiteness guard.
  if (!(q[0].allFinite() && Point3(q[1] - q[0]).allFinite() && Point3(q[3] - q[0]).allFinite())) return Point3::Zero();
  return detail::unit_or_zero((Point3::Zero() + splits.u[0]) + splits.v[0]);
}

TangentFrame quad_frame(const std::array<Point3, 4>& q) { return quad_frame_with_normal(q, polygon_normal(q)); }
TangentFrame quad_frame(const std::array<Point3, 4>& q, const QuadSplits& splits) {
  return quad_frame_with_normal(q, polygon_normal(q, splits));
}

Point3 quad_normal(const std::array<Point3, 4>& q) {
  return in_xy_plane_facing_up(q) ? Point3(Point3::UnitZ()) : polygon_normal(q);
}
Point3 quad_normal(const std::array<Point3, 4>& q, const QuadSplits& splits) {
  const Point3 normal = polygon_normal(q, splits);
  return at_one_z(q) && normal.z() > 0 ? Point3(Point3::UnitZ()) : normal;
}

std::vector<Point3> triangle_normals(const TriMesh& mesh, int threads) {
  std::vector<Point3> normals(mesh.triangles.size());
  detail::for_each_block(normals.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      const auto& tri = mesh.triangles[t];
      normals[t] = triangle_normal(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    }
  });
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

std::vector<uint8_t> feature_edge_flags(const EdgeTopology& topology, const std::vector<Point3>& normals,
                                        double max_dihedral_deg, int threads) {
  // Unit normals whose dot product clears the limit's cosine by 1e-6 are less than the limit apart, whatever the
  // rounding of either (a few ulps): only the others need their angle (atan2). Zero normals have angle 0.
  const double clear = std::cos(max_dihedral_deg * std::numbers::pi / 180) + 1e-6;
  std::vector<uint8_t> feature(topology.edges.size(), 0);
  detail::for_each_block(feature.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t e = begin; e < end; ++e) {
      const auto [f0, f1] = topology.edge_faces[e];
      if (topology.edge_face_count[e] != 2 || f1 == kNone) continue;
      const Point3 &n0 = normals[f0], &n1 = normals[f1];
      feature[e] = n0.dot(n1) < clear && angle_between_deg(n0, n1) > max_dihedral_deg;
    }
  });
  return feature;
}

std::vector<TaggedEdge> feature_edges(const TriAdjacency& adjacency, const std::vector<Point3>& normals,
                                      double max_dihedral_deg, int threads) {
  return feature_edges(adjacency.topology, feature_edge_flags(adjacency.topology, normals, max_dihedral_deg, threads));
}

std::vector<TaggedEdge> feature_edges(const EdgeTopology& topology, const std::vector<uint8_t>& flags) {
  std::vector<TaggedEdge> features;
  for (size_t e = 0; e < flags.size(); ++e)
    if (flags[e]) features.push_back({topology.edges[e][0], topology.edges[e][1], kFeatureEdgeTag});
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
