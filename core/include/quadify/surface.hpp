// Surfaces in space: triangle normals, an element's tangent frame, the best-fit plane of a quad, vertex normals.
// A planar stage reads an element through its frame: the planar measures of quality.hpp then apply unchanged,
// and a mesh in the plane z = const has the frame of the plane itself, which reads (x, y) exactly.
#pragma once

#include <array>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"

namespace quadify {

// An orthonormal frame (e1, e2, n = e1 × e2) at origin: the tangent plane of an element.
struct TangentFrame {
  Point3 origin = Point3::Zero();
  Point3 e1 = Point3::UnitX(), e2 = Point3::UnitY(), n = Point3::UnitZ();
  bool is_xy = true;  // the frame of the plane z = const: to_plane and tangent read (x, y) with no arithmetic

  // The point's coordinates in the plane (its projection onto it).
  Point2 to_plane(const Point3& p) const {
    if (is_xy) return xy(p);
    const Point3 d = p - origin;
    return {d.dot(e1), d.dot(e2)};
  }
  // The tangent components of a vector (its projection onto the plane).
  Point2 tangent(const Point3& v) const { return is_xy ? xy(v) : Point2(v.dot(e1), v.dot(e2)); }
  // The vector of tangent components u.
  Point3 to_space(const Point2& u) const { return u.x() * e1 + u.y() * e2; }
};

// The frame with normal `normal` (unit) at `origin`, e1 along `along` projected onto the plane (or, if that is
// zero, along the coordinate axis least aligned with the normal).
TangentFrame frame_of_plane(const Point3& origin, const Point3& normal, const Point3& along);

// The frame at the origin with unit normal `normal`, e1 along the coordinate axis least aligned with it (x unless
// the normal is nearest x, then y), made orthogonal to it: a tangent basis where no element gives a first side.
// For ±z, e1 is x exactly.
TangentFrame tangent_frame(const Point3& normal);

namespace detail {
// v / |v|, or zero where |v| is not positive: polygon_normal's last step.
inline Point3 unit_or_zero(const Point3& v) {
  const double length = v.norm();
  return length > 0 ? Point3(v / length) : Point3::Zero();
}
}  // namespace detail

// The unit normal of (a, b, c), counter-clockwise seen from its tip; zero for a degenerate triangle.
Point3 triangle_normal(const Point3& a, const Point3& b, const Point3& c);
// The unit normal of a polygon's best-fit plane (Newell's: the sum of its corners' cross products); zero if none.
template <size_t N>
Point3 polygon_normal(const std::array<Point3, N>& p) {
  static_assert(N >= 3);
  // Σ (p_k − p_0) × (p_k+1 − p_0), relative to p_0 to keep precision, summed in scalars: the same arithmetic as
  // Point3's cross and +=, which the compiler kept in memory between the terms (five times slower). The first and
  // last terms have the factor p_0 − p_0 = 0: with finite corners each is ±0, which leaves a sum begun at +0 as it is
  // (no partial sum is −0), so they are not computed; the bits are those of the whole sum. Where p_0, p_1 − p_0 or
  // p_N−1 − p_0 is not finite those terms are NaN, and so is the sum: zero, as here.
  const Point3 first = p[1] - p[0], last = p[N - 1] - p[0];
  if (!(p[0].allFinite() && first.allFinite() && last.allFinite())) return Point3::Zero();
  double x = 0, y = 0, z = 0;
  for (size_t k = 1; k + 1 < N; ++k) {
    const Point3 u = p[k] - p[0], v = p[k + 1] - p[0];
    x += u.y() * v.z() - u.z() * v.y();
    y += u.z() * v.x() - u.x() * v.z();
    z += u.x() * v.y() - u.y() * v.x();
  }
  return detail::unit_or_zero(Point3(x, y, z));
}

// The unnormalised normals of a quad's two diagonal splits, split k (k = 0 along q0–q2, 1 along q1–q3) with a = q_k,
// b, c, d the corners after it: u[k] = (b − a) × (c − a) and v[k] = (c − a) × (d − a). What the warp measures compare
// (quality.hpp), and the first split's are the two terms of the quad's Newell sum: computed once for all of them.
struct QuadSplits {
  std::array<Point3, 2> u, v;
};
QuadSplits quad_splits(const std::array<Point3, 4>& q);
// polygon_normal(q), bit for bit, from q's splits: its sum Σ (p_k − p_0) × (p_k+1 − p_0) is (0 + u[0]) + v[0].
Point3 polygon_normal(const std::array<Point3, 4>& q, const QuadSplits& splits);

// The frame of a triangle (e1 along its first side) and of a quad's best-fit plane (e1 along q0→q1, origin at the
// corners' mean): the plane itself (is_xy) for corners at one z whose normal is +z. The quad's with its splits given
// (quad_splits(q)) reads its normal from them: the same frame.
TangentFrame triangle_frame(const Point3& a, const Point3& b, const Point3& c);
TangentFrame quad_frame(const std::array<Point3, 4>& q);
TangentFrame quad_frame(const std::array<Point3, 4>& q, const QuadSplits& splits);
// quad_frame(q).n without the frame's tangents.
Point3 quad_normal(const std::array<Point3, 4>& q);
Point3 quad_normal(const std::array<Point3, 4>& q, const QuadSplits& splits);

// The corners of an element in space, and in a frame.
template <typename Index, size_t N>
std::array<Point3, N> corners3(const std::vector<Point3>& vertices, const std::array<Index, N>& element) {
  std::array<Point3, N> out;
  for (size_t k = 0; k < N; ++k) out[k] = vertices[element[k]];
  return out;
}
template <size_t N>
std::array<Point2, N> in_frame(const TangentFrame& frame, const std::array<Point3, N>& p) {
  std::array<Point2, N> out;
  for (size_t k = 0; k < N; ++k) out[k] = frame.to_plane(p[k]);
  return out;
}

// Per triangle: its unit normal (zero where degenerate). On up to `threads` threads (0: all cores).
std::vector<Point3> triangle_normals(const TriMesh& mesh, int threads = 1);
// Per vertex: the area-weighted mean of the normals of its triangles, unit (zero for a vertex of none).
std::vector<Point3> vertex_normals(const TriMesh& mesh);

// Per edge of the topology: 1 for an interior edge of a surface (two triangles) whose triangles' normals
// (triangle_normals) differ by more than max_dihedral_deg (angle_between_deg), else 0. On up to `threads` threads.
std::vector<uint8_t> feature_edge_flags(const EdgeTopology& topology, const std::vector<Point3>& normals,
                                        double max_dihedral_deg, int threads = 1);
// Those edges, tagged kFeatureEdgeTag, in edge order.
std::vector<TaggedEdge> feature_edges(const TriAdjacency& adjacency, const std::vector<Point3>& normals,
                                      double max_dihedral_deg, int threads = 1);
// The edges flagged (feature_edge_flags' flags of `topology`), tagged kFeatureEdgeTag, in edge order.
std::vector<TaggedEdge> feature_edges(const EdgeTopology& topology, const std::vector<uint8_t>& flags);

// Whether every vertex has the same z: the planar case, which every stage reads in (x, y) as before.
bool is_planar(const std::vector<Point3>& vertices);

// A tangent vector v of the plane with unit normal `from`, carried onto the plane with unit normal `to` by the
// smallest rotation taking ±from (the sign nearer `to`) to `to`: lengths and angles kept, so the four arms of a cross
// stay a cross (a projection would not). v itself when the normals agree.
Point3 rotate_onto(const Point3& v, const Point3& from, const Point3& to);

// The angle in degrees between two unit normals (0 for a zero normal).
double angle_between_deg(const Point3& n0, const Point3& n1);

}  // namespace quadify
