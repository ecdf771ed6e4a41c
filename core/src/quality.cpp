#include "quadify/quality.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace quadify {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kConvexTolerance = 1e-12;  // relative to the product of the two edge lengths

Point left_normal(const Point& u) {
  return {-u.y(), u.x()};
}

}  // namespace

double cross(const Point& a, const Point& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double triangle_signed_area(const Point& a, const Point& b, const Point& c) {
  return 0.5 * cross(b - a, c - a);
}

double circumradius(const Point& a, const Point& b, const Point& c) {
  const double twice_area = std::abs(cross(b - a, c - a));
  if (twice_area == 0) return std::numeric_limits<double>::infinity();
  return (b - a).norm() * (c - b).norm() * (a - c).norm() / (2 * twice_area);
}

double tangent_circle_radius(const Point& a, const Point& b, const Point& c, const Point& d) {
  // Centre x and radius r solve n_i · x − r = n_i · p_i for the three lines, n_i the unit left normal.
  const Point segs[3][2] = {{a, b}, {b, c}, {c, d}};
  Eigen::Matrix3d A;
  Eigen::Vector3d rhs;
  for (int i = 0; i < 3; ++i) {
    const Point u = segs[i][1] - segs[i][0];
    const double len = u.norm();
    if (len == 0) return std::numeric_limits<double>::quiet_NaN();
    const Point n = left_normal(u / len);
    A.row(i) << n.x(), n.y(), -1.0;
    rhs(i) = n.dot(segs[i][0]);
  }
  const double det = A.determinant();
  if (!(std::abs(det) > 1e-12)) return std::numeric_limits<double>::quiet_NaN();
  return A.partialPivLu().solve(rhs)(2);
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
  if (!is_strictly_convex(q)) return 1.0;
  double R = 0;  // largest circumradius over the four corner triangles
  for (int k = 0; k < 4; ++k) R = std::max(R, circumradius(q[k], q[(k + 1) % 4], q[(k + 2) % 4]));
  double r = std::numeric_limits<double>::infinity();  // smallest tangent circle over runs of three edges
  for (int k = 0; k < 4; ++k) {
    const double rk = tangent_circle_radius(q[k], q[(k + 1) % 4], q[(k + 2) % 4], q[(k + 3) % 4]);
    if (rk > 0) r = std::min(r, rk);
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
