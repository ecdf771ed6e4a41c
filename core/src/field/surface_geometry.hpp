// Internal to the field module: the little surface geometry the surface field builders need (triangle and vertex
// normals, a tangent basis, feature edges) until the core's surface layer provides it.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"

namespace quadify::detail {

// (b − a) × (c − a): twice the area times the unit normal of the triangle (a, b, c).
inline Point3 area_normal(const std::vector<Point3>& vertices, const std::array<Index, 3>& t) {
  return cross(vertices[t[1]] - vertices[t[0]], vertices[t[2]] - vertices[t[0]]);
}

// Unit normal of every triangle (zero for a degenerate one).
inline std::vector<Point3> triangle_normals(const std::vector<Point3>& vertices,
                                            const std::vector<std::array<Index, 3>>& triangles) {
  std::vector<Point3> normals(triangles.size(), Point3::Zero());
  for (size_t t = 0; t < triangles.size(); ++t) {
    const Point3 n = area_normal(vertices, triangles[t]);
    const double length = n.norm();
    if (length > 0) normals[t] = n / length;
  }
  return normals;
}

// Area-weighted unit normal of every vertex (zero for a vertex of no triangle, or where they cancel).
inline std::vector<Point3> vertex_normals(const std::vector<Point3>& vertices,
                                          const std::vector<std::array<Index, 3>>& triangles) {
  std::vector<Point3> normals(vertices.size(), Point3::Zero());
  for (const auto& t : triangles) {
    const Point3 n = area_normal(vertices, t);
    for (Index v : t) normals[v] += n;
  }
  for (Point3& n : normals) {
    const double length = n.norm();
    if (length > 0) n /= length;
  }
  return normals;
}

// Two unit vectors e1, e2 with (e1, e2, n) right-handed and orthonormal, for a unit n; for n = +z, (x, y).
inline std::array<Point3, 2> tangent_basis(const Point3& n) {
  // The axis least aligned with n, made orthogonal to it (Gram-Schmidt); +z gives e1 = x exactly.
  Point3 axis = Point3::UnitX();
  if (std::abs(n.x()) > std::abs(n.y()) && std::abs(n.x()) > std::abs(n.z())) axis = Point3::UnitY();
  const Point3 e1 = (axis - axis.dot(n) * n).normalized();
  return {e1, n.cross(e1)};
}

// The components of d in the basis (e1, e2) of a tangent plane, and back.
inline Point2 in_plane(const Point3& d, const std::array<Point3, 2>& basis) {
  return {d.dot(basis[0]), d.dot(basis[1])};
}
inline Point3 from_plane(const Point2& u, const std::array<Point3, 2>& basis) {
  return u.x() * basis[0] + u.y() * basis[1];
}

// Whether the interior edge between triangles with unit normals n0 and n1 is a feature edge: their normals
// differ by more than max_dihedral_deg.
inline bool is_feature_edge(const Point3& n0, const Point3& n1, double max_dihedral_deg) {
  const double angle = std::atan2(n0.cross(n1).norm(), n0.dot(n1)) * 180 / M_PI;
  return angle > max_dihedral_deg;
}

}  // namespace quadify::detail
