#include "quadify/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadify {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

}  // namespace

double geometric_irregularity(const Quad& q) {  // eq. 6
  // Everything from the four edges: lengths, unit left normals, and the lines' offsets relative to q[0].
  Point2 e[4], n[4];
  double len[4], offset[4];
  for (int k = 0; k < 4; ++k) {
    e[k] = q[(k + 1) % 4] - q[k];
    len[k] = e[k].norm();
    if (!(len[k] > 0)) return 1.0;
    n[k] = turn_left(e[k] / len[k]);
    offset[k] = n[k].dot(q[k] - q[0]);
  }
  double turn[4];  // cross(e_k, e_k+1): twice the area of corner triangle (q_k, q_k+1, q_k+2)
  for (int k = 0; k < 4; ++k) {
    turn[k] = cross(e[k], e[(k + 1) % 4]);
    if (!(turn[k] > kStrictConvexity * len[k] * len[(k + 1) % 4])) return 1.0;  // not strictly convex
  }
  const double diagonal[2] = {(q[2] - q[0]).norm(), (q[3] - q[1]).norm()};
  double R = 0;  // largest circumradius of the four corner triangles
  for (int k = 0; k < 4; ++k)
    R = std::max(R, circumradius_from_sides(len[k], len[(k + 1) % 4], diagonal[k % 2], turn[k]));
  double r = std::numeric_limits<double>::infinity();  // smallest tangent circle over runs of three edges
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4, k2 = (k + 2) % 4;
    const double rk = tangent_radius_of_lines(n[k], n[k1], n[k2], offset[k], offset[k1], offset[k2]);
    if (rk > 0) r = std::min(r, rk);  // skips singular runs (NaN) and circles on the outer side
  }
  if (!std::isfinite(R) || !std::isfinite(r)) return 1.0;
  return std::clamp(1.0 - kSqrt2 * r / R, 0.0, 1.0);
}

double directionality_error(const Quad& q, const Point2& d) {  // eq. 7
  if (d.squaredNorm() == 0) return 0.0;
  const Point2 n_cross_d = turn_left(d);
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    const Point2 e = q[(k + 1) % 4] - q[k];
    const double len = e.norm();
    if (len == 0) return 1.0;
    sum += std::max(std::abs(e.dot(d)), std::abs(e.dot(n_cross_d))) / len;
  }
  return std::clamp((2 + kSqrt2) * (1 - sum / 4), 0.0, 1.0);
}

double scaled_jacobian(const Quad& q) {
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const Point2 to_next = q[(k + 1) % 4] - q[k];
    const Point2 to_prev = q[(k + 3) % 4] - q[k];
    worst = std::min(worst, signed_sine(to_next, to_prev));
  }
  return worst;
}

double triangle_scaled_jacobian(const Point2& a, const Point2& b, const Point2& c) {
  const Point2 p[3] = {a, b, c};
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Point2 to_next = p[(k + 1) % 3] - p[k];
    const Point2 to_prev = p[(k + 2) % 3] - p[k];
    worst = std::min(worst, signed_sine(to_next, to_prev));
  }
  return worst * 2 / std::sqrt(3.0);  // sin 60° → 1
}

}  // namespace quadify
