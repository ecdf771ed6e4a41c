// The one geometry layer: points, cross products, areas, circles, angles and orientation predicates.
// Every function that makes sense in any dimension is written once for Eigen vectors of 2 or 3 components (the
// plane is the special case of space whose normal is +z); the planar-only ones (a signed area, a tangent circle
// of lines in the plane) say so, and a 3D element reaches them through its own frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace quadify {

using Point2 = Eigen::Vector2d;
using Point3 = Eigen::Vector3d;

// The (x, y) of a point: how a planar stage reads a mesh vertex (the components themselves, no arithmetic).
inline Point2 xy(const Point3& p) { return {p.x(), p.y()}; }
inline const Point2& xy(const Point2& p) { return p; }

// The number of components of an Eigen vector type (or expression): 2 or 3.
template <typename V>
constexpr int dimension_of = static_cast<int>(V::RowsAtCompileTime);

// ---------------------------------------------------------------------------------------------------------------
// Products and lengths

// a × b: the z component (a scalar) in the plane, the vector in space.
template <typename A, typename B>
auto cross(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  static_assert(dimension_of<A> == dimension_of<B> && (dimension_of<A> == 2 || dimension_of<A> == 3));
  if constexpr (dimension_of<A> == 2) {
    return a.x() * b.y() - a.y() * b.x();
  } else {
    return Point3(a.cross(b));
  }
}

// |a × b|, twice the area of the triangle a and b span; in the plane, |z of a × b|.
template <typename A, typename B>
double cross_norm(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  if constexpr (dimension_of<A> == 2) {
    return std::abs(cross(a, b));
  } else {
    return cross(a, b).norm();
  }
}

// |v| as std::hypot gives it to a few ulps, at sqrt's cost where v's squared length is a normal double (hypot's
// own range guard, for a v so large or small that its squares overflow or underflow, only there).
inline double length_fast(const Point2& v) {
  const double squared = v.squaredNorm();
  return std::isnormal(squared) ? std::sqrt(squared) : std::hypot(v.x(), v.y());
}

// u turned +90° about the normal: (−u.y, u.x) in the plane (normal +z), normal × u in space.
inline Point2 turn_left(const Point2& u) { return {-u.y(), u.x()}; }
inline Point3 turn_left(const Point3& u, const Point3& normal) { return normal.cross(u); }

// The sine of the angle from u to v: signed (positive counter-clockwise) in the plane; 0 if either is zero.
inline double signed_sine(const Point2& u, const Point2& v) {
  const double lengths = u.norm() * v.norm();
  return lengths > 0 ? cross(u, v) / lengths : 0.0;
}

// cot of the angle at a between the sides a→b and a→c (either orientation); 0 where the sides are parallel.
template <typename P>
double cotangent(const P& a, const P& b, const P& c) {
  const P u = b - a, v = c - a;
  const double sine_length = cross_norm(u, v);
  return sine_length > 0 ? u.dot(v) / sine_length : 0.0;
}

// ---------------------------------------------------------------------------------------------------------------
// Triangles

// Positive where a, b, c run counter-clockwise (planar).
inline double triangle_signed_area(const Point2& a, const Point2& b, const Point2& c) {
  return 0.5 * cross(b - a, c - a);
}

// The orientation predicate: +1 counter-clockwise, −1 clockwise, 0 collinear (planar, not exact arithmetic).
inline int orientation(const Point2& a, const Point2& b, const Point2& c) {
  const double twice_area = cross(b - a, c - a);
  return (twice_area > 0) - (twice_area < 0);
}

// The circumradius from the three side lengths and twice the area (abc / 4·area); +inf for zero area.
inline double circumradius_from_sides(double a, double b, double c, double twice_area) {
  return twice_area == 0 ? std::numeric_limits<double>::infinity() : a * b * c / (2 * std::abs(twice_area));
}

// Radius of the circle through a, b and c, in any dimension; +inf for collinear points.
template <typename P>
double circumradius(const P& a, const P& b, const P& c) {
  return circumradius_from_sides((b - a).norm(), (c - b).norm(), (a - c).norm(), cross_norm(b - a, c - a));
}

// Barycentric coordinates of p in the planar triangle (a, b, c), given twice its signed area (either orientation).
inline std::array<double, 3> barycentric(const Point2& p, const Point2& a, const Point2& b, const Point2& c,
                                         double twice_area) {
  const double l1 = cross(p - a, c - a) / twice_area, l2 = cross(b - a, p - a) / twice_area;
  return {1 - l1 - l2, l1, l2};
}

// The squared distance from p to the segment (a, b), and the parameter in [0, 1] of the point of it nearest to p.
template <typename P>
std::pair<double, double> segment_distance2(const P& p, const P& a, const P& b) {
  const P ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return {(a + t * ab - p).squaredNorm(), t};
}

// ---------------------------------------------------------------------------------------------------------------
// Circles tangent to lines (planar: eq. 6's inscribed circle)

// The circle tangent to three lines n_i · x = h_i (n_i unit normals pointing to the inner side): its centre x and
// radius r solve n_i · x − r = h_i. Rows (n_i.x, n_i.y, −1 | h_i); r by Cramer's rule. NaN if singular.
inline double tangent_radius_of_lines(const Point2& n0, const Point2& n1, const Point2& n2, double h0, double h1,
                                      double h2) {
  const double m0 = cross(n1, n2), m1 = cross(n0, n2), m2 = cross(n0, n1);  // minors of the third column
  const double det = -(m0 - m1 + m2);
  if (!(std::abs(det) > 1e-12)) return std::numeric_limits<double>::quiet_NaN();
  return (h0 * m0 - h1 * m1 + h2 * m2) / det;
}

// Radius of the circle tangent to the lines ab, bc and cd with its centre on the left of all three
// (the inner side of a counter-clockwise polygon); <= 0 or NaN where no such circle exists.
double tangent_circle_radius(const Point2& a, const Point2& b, const Point2& c, const Point2& d);

// ---------------------------------------------------------------------------------------------------------------
// Quads (planar)

using Quad = std::array<Point2, 4>;  // corners in counter-clockwise order

// The (x, y) corners of an element given by vertex indices.
template <typename Points, typename Index, size_t N>
std::array<Point2, N> corners(const Points& vertices, const std::array<Index, N>& element) {
  std::array<Point2, N> out;
  for (size_t k = 0; k < N; ++k) out[k] = xy(vertices[element[k]]);
  return out;
}

// A corner is strictly convex where the cross product of its two sides exceeds this times their lengths' product.
constexpr double kStrictConvexity = 1e-12;
// Every corner turns left strictly (kStrictConvexity).
bool is_strictly_convex(const Quad& q);
Point2 quad_centroid(const Quad& q);  // area centroid; the vertex mean if the area is zero

// ---------------------------------------------------------------------------------------------------------------
// Point2 sets

// The axis-aligned box of the points added (empty: lo = +inf, hi = −inf).
template <typename P>
struct BoundingBox {
  P lo = P::Constant(std::numeric_limits<double>::infinity());
  P hi = P::Constant(-std::numeric_limits<double>::infinity());

  void add(const P& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  P size() const { return hi - lo; }
};

}  // namespace quadify
