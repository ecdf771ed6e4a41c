#include "quadify/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadify {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kConvexTolerance = 1e-12;  // relative to the product of the two edge lengths

Point left_normal(const Point& u) { return {-u.y(), u.x()}; }

// The circle tangent to three lines n_i · x = h_i (n_i unit normals pointing to the inner side): its centre
// x and radius r solve n_i · x − r = h_i. Rows (n_i.x, n_i.y, −1 | h_i); r by Cramer's rule. NaN if singular.
double tangent_radius_of_lines(const Point& n0, const Point& n1, const Point& n2, double h0, double h1, double h2) {
  const double m0 = cross(n1, n2), m1 = cross(n0, n2), m2 = cross(n0, n1);  // minors of the third column
  const double det = -(m0 - m1 + m2);
  if (!(std::abs(det) > 1e-12)) return std::numeric_limits<double>::quiet_NaN();
  return (h0 * m0 - h1 * m1 + h2 * m2) / det;
}

// abc / (4 · area), from the three side lengths and twice the signed area.
double circumradius_of(double a, double b, double c, double twice_area) {
  return twice_area == 0 ? std::numeric_limits<double>::infinity() : a * b * c / (2 * std::abs(twice_area));
}

}  // namespace

double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }

double triangle_signed_area(const Point& a, const Point& b, const Point& c) { return 0.5 * cross(b - a, c - a); }

double circumradius(const Point& a, const Point& b, const Point& c) {
  return circumradius_of((b - a).norm(), (c - b).norm(), (a - c).norm(), cross(b - a, c - a));
}

double tangent_circle_radius(const Point& a, const Point& b, const Point& c, const Point& d) {
  const Point u[3] = {b - a, c - b, d - c};
  Point n[3];
  for (int i = 0; i < 3; ++i) {
    const double len = u[i].norm();
    if (len == 0) return std::numeric_limits<double>::quiet_NaN();
    n[i] = left_normal(u[i] / len);
  }
  // Offsets relative to a, so that far-off coordinates keep their precision.
  return tangent_radius_of_lines(n[0], n[1], n[2], 0.0, n[1].dot(b - a), n[2].dot(c - a));
}

bool is_strictly_convex(const Quad& q) {
  for (int k = 0; k < 4; ++k) {
    const Point e0 = q[(k + 1) % 4] - q[k];
    const Point e1 = q[(k + 2) % 4] - q[(k + 1) % 4];
    if (!(cross(e0, e1) > kConvexTolerance * e0.norm() * e1.norm())) return false;
  }
  return true;
}

Point quad_centroid(const Quad& q) {
  const Point& o = q[0];  // relative to a corner, so that far-off coordinates keep their precision
  double area2 = 0;
  Point c = Point::Zero();
  for (int k = 1; k < 3; ++k) {  // fan of two triangles from q[0]
    const Point a = q[k] - o, b = q[k + 1] - o;
    const double w = cross(a, b);
    area2 += w;
    c += w * (a + b);
  }
  return area2 != 0 ? Point(o + c / (3 * area2)) : Point((q[0] + q[1] + q[2] + q[3]) / 4);
}

double geometric_irregularity(const Quad& q) {  // eq. 6
  // Everything from the four edges: lengths, unit left normals, and the lines' offsets relative to q[0].
  Point e[4], n[4];
  double len[4], offset[4];
  for (int k = 0; k < 4; ++k) {
    e[k] = q[(k + 1) % 4] - q[k];
    len[k] = e[k].norm();
    if (!(len[k] > 0)) return 1.0;
    n[k] = left_normal(e[k] / len[k]);
    offset[k] = n[k].dot(q[k] - q[0]);
  }
  double turn[4];  // cross(e_k, e_k+1): twice the area of corner triangle (q_k, q_k+1, q_k+2)
  for (int k = 0; k < 4; ++k) {
    turn[k] = cross(e[k], e[(k + 1) % 4]);
    if (!(turn[k] > kConvexTolerance * len[k] * len[(k + 1) % 4])) return 1.0;  // not strictly convex
  }
  const double diagonal[2] = {(q[2] - q[0]).norm(), (q[3] - q[1]).norm()};
  double R = 0;  // largest circumradius of the four corner triangles
  for (int k = 0; k < 4; ++k) R = std::max(R, circumradius_of(len[k], len[(k + 1) % 4], diagonal[k % 2], turn[k]));
  double r = std::numeric_limits<double>::infinity();  // smallest tangent circle over runs of three edges
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4, k2 = (k + 2) % 4;
    const double rk = tangent_radius_of_lines(n[k], n[k1], n[k2], offset[k], offset[k1], offset[k2]);
    if (rk > 0) r = std::min(r, rk);  // skips singular runs (NaN) and circles on the outer side
  }
  if (!std::isfinite(R) || !std::isfinite(r)) return 1.0;
  return std::clamp(1.0 - kSqrt2 * r / R, 0.0, 1.0);
}

double directionality_error(const Quad& q, const Point& d) {  // eq. 7
  if (d.squaredNorm() == 0) return 0.0;
  const Point n_cross_d = left_normal(d);
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    const Point e = q[(k + 1) % 4] - q[k];
    const double len = e.norm();
    if (len == 0) return 1.0;
    sum += std::max(std::abs(e.dot(d)), std::abs(e.dot(n_cross_d))) / len;
  }
  return std::clamp((2 + kSqrt2) * (1 - sum / 4), 0.0, 1.0);
}

double scaled_jacobian(const Quad& q) {
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const Point to_next = q[(k + 1) % 4] - q[k];
    const Point to_prev = q[(k + 3) % 4] - q[k];
    const double lengths = to_next.norm() * to_prev.norm();
    worst = std::min(worst, lengths > 0 ? cross(to_next, to_prev) / lengths : 0.0);
  }
  return worst;
}

double triangle_scaled_jacobian(const Point& a, const Point& b, const Point& c) {
  const Point p[3] = {a, b, c};
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Point to_next = p[(k + 1) % 3] - p[k];
    const Point to_prev = p[(k + 2) % 3] - p[k];
    const double lengths = to_next.norm() * to_prev.norm();
    worst = std::min(worst, lengths > 0 ? cross(to_next, to_prev) / lengths : 0.0);
  }
  return worst * 2 / std::sqrt(3.0);  // sin 60° → 1
}

}  // namespace quadify
