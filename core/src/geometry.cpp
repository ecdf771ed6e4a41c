#include "quadify/geometry.hpp"

namespace quadify {
double tangent_circle_radius(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const Point2 u[3] = {b - a, c - b, d - c};
  Point2 n[3];
  for (int i = 0; i < 3; ++i) {
    const double len = u[i].norm();
    if (len == 0) return std::numeric_limits<double>::quiet_NaN();
    n[i] = turn_left(u[i] / len);
  }
  // Offsets relative to a, so that far-off coordinates keep their precision.
  return tangent_radius_of_lines(n[0], n[1], n[2], 0.0, n[1].dot(b - a), n[2].dot(c - a));
}

bool is_strictly_convex(const Quad& q) {
  for (int k = 0; k < 4; ++k) {
    const Point2 e0 = q[(k + 1) % 4] - q[k];
    const Point2 e1 = q[(k + 2) % 4] - q[(k + 1) % 4];
    if (!(cross(e0, e1) > kStrictConvexity * e0.norm() * e1.norm())) return false;
  }
  return true;
}

Point2 quad_centroid(const Quad& q) {
  const Point2& o = q[0];  // relative to a corner, so that far-off coordinates keep their precision
  double area2 = 0;
  Point2 c = Point2::Zero();
  for (int k = 1; k < 3; ++k) {  // fan of two triangles from q[0]
    const Point2 a = q[k] - o, b = q[k + 1] - o;
    const double w = cross(a, b);
    area2 += w;
    c += w * (a + b);
  }
  return area2 != 0 ? Point2(o + c / (3 * area2)) : Point2((q[0] + q[1] + q[2] + q[3]) / 4);
}

}  // namespace quadify
