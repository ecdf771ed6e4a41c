#include "quadify/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace quadify {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

}  // namespace

double geometric_irregularity(const Quad& q) { return geometric_irregularity(q, quad_sides(q)); }

double geometric_irregularity(const Quad& q, const QuadSidesOf<Point2>& sides) {  // eq. 6
  // Everything from the four edges: lengths, unit left normals, and the lines' offsets relative to q[0].
  const auto& [e, len] = sides;
  Point2 n[4];
  double offset[4];
  for (int k = 0; k < 4; ++k) {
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

double directionality_error(const Quad& q, const Point2& d) { return directionality_error(quad_sides(q), d); }

double directionality_error(const QuadSidesOf<Point2>& sides, const Point2& d) {  // eq. 7
  if (d.squaredNorm() == 0) return 0.0;
  const Point2 n_cross_d = turn_left(d);
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    const Point2& e = sides.side[k];
    const double len = sides.length[k];
    if (len == 0) return 1.0;
    sum += std::max(std::abs(e.dot(d)), std::abs(e.dot(n_cross_d))) / len;
  }
  return std::clamp((2 + kSqrt2) * (1 - sum / 4), 0.0, 1.0);
}

double scaled_jacobian(const Quad& q) {
  // signed_sine(q_k+1 − q_k, q_k−1 − q_k) at each corner k, each side's length computed once for its two corners:
  // q_k−1 − q_k is exactly −(q_k − q_k−1), so the products are the same bits.
  const auto [side, length] = quad_sides(q);
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const double lengths = length[k] * length[(k + 3) % 4];
    worst = std::min(worst, lengths > 0 ? cross(side[k], Point2(-side[(k + 3) % 4])) / lengths : 0.0);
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

SurfaceQuad surface_quad(const std::array<Point3, 4>& corners) { return surface_quad(corners, quad_splits(corners)); }

SurfaceQuad surface_quad(const std::array<Point3, 4>& corners, const QuadSplits& splits) {
  SurfaceQuad q{corners, quad_frame(corners, splits), {}};
  q.in_plane = in_frame(q.frame, corners);
  return q;
}

double directionality_error(const SurfaceQuad& q, const FieldView& field, int32_t t0, int32_t t1) {  // eq. 7
  if (field.is_planar()) return directionality_error(q.in_plane, field.in_plane(q.in_plane, t0, t1));
  const FieldPoint point = directionality_point(q, t0, t1);
  FieldView::Read read;
  field.begin_read(point.triangle, point.at, read);
  field.blend(read);
  field.decode(read);
  return end_directionality(q, field, read);
}

FieldPoint directionality_point(const SurfaceQuad& q, int32_t t0, int32_t t1) {
  const Point2 centroid = quad_centroid(q.in_plane);
  return {static_cast<size_t>(source_triangle_at(q.in_plane, centroid, t0, t1)),
          q.frame.origin + q.frame.to_space(centroid)};
}

double end_directionality(const SurfaceQuad& q, const FieldView& field, const FieldView::Read& read) {
  return directionality_error(q.in_plane, directionality_tangent(q.frame, field, read));
}

Point2 directionality_tangent(const TangentFrame& frame, const FieldView& field, const FieldView::Read& read) {
  const Point2 tangent = frame.tangent(field.direction_onto(read, frame.n));
  const double length = tangent.norm();
  return length > 0 ? Point2(tangent / length) : Point2::Zero();
}

double surface_scaled_jacobian(const std::array<Point3, 4>& q) { return surface_scaled_jacobian(q, polygon_normal(q)); }

double surface_scaled_jacobian(const std::array<Point3, 4>& q, const Point3& n) {
  return surface_scaled_jacobian(quad_sides(q), n);
}

double surface_scaled_jacobian(const QuadSidesOf<Point3>& sides, const Point3& n) {
  // Each side's length computed once for its two corners, as in scaled_jacobian: the same bits.
  const auto& [side, length] = sides;
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const Point3 to_prev = -side[(k + 3) % 4];  // q_k−1 − q_k, exactly
    const double lengths = length[k] * length[(k + 3) % 4];
    worst = std::min(worst, lengths > 0 ? side[k].cross(to_prev).dot(n) / lengths : 0.0);
  }
  return worst;
}

namespace {

// Whether q's corners are at one z and its four split triangles all turn the same way by more than rounding can
// blur: then every normal is exactly (±0, ±0, s) for one sign s, and warp_deg is exactly 0 (atan2(0, 1)).
bool flat_and_consistently_turning(const std::array<Point3, 4>& q) {
  if (q[1].z() != q[0].z() || q[2].z() != q[0].z() || q[3].z() != q[0].z()) return false;
  int positive = 0;
  for (int k = 0; k < 2; ++k) {  // the splits along q0–q2 and along q1–q3, as warp_deg below
    const Point3 &a = q[k], &b = q[k + 1], &c = q[k + 2], &d = q[(k + 3) % 4];
    const Point2 ab = xy(Point3(b - a)), ac = xy(Point3(c - a)), ad = xy(Point3(d - a));
    for (const double z : {cross(ab, ac), cross(ac, ad)}) {
      // |z| squared is a normal double, so the normal's length is |z| and its z is ±1 exactly.
      if (!(std::abs(z) > 1e-150 && std::abs(z) < 1e150)) return false;
      positive += z > 0;
    }
  }
  return positive == 0 || positive == 4;
}

}  // namespace

double warp_deg(const std::array<Point3, 4>& q) {
  if (flat_and_consistently_turning(q)) return 0;  // the planar path's every quad, without four normals
  double worst = 0;
  for (int k = 0; k < 2; ++k) {  // the splits along q0–q2 and along q1–q3
    const Point3 &a = q[k], &b = q[k + 1], &c = q[k + 2], &d = q[(k + 3) % 4];
    worst = std::max(worst, angle_between_deg(triangle_normal(a, b, c), triangle_normal(a, c, d)));
  }
  return worst;
}

namespace {

// dot < c·√product, exactly as that expression rounds, mostly without the square root: where the product and c² times
// it are far from under- and overflow and their squares differ by more than 1e-10 of them (each rounding moves them
// by about 1e-16), the order of dot² and c²·product is the order of |dot| and the rounded |c·√product|, and a dot of
// the other sign than c (or zero) is decided by the signs; only the others take the root.
bool below_c_root(double dot, double c, double product) {
  if (product >= 1e-280 && product <= 1e280 && std::abs(c) >= 1e-10 && std::abs(c) <= 4 && std::isfinite(dot)) {
    if (c > 0 && !(dot > 0)) return true;  // c·√product is positive, normal
    if (c < 0 && !(dot < 0)) return false;
    const double dot2 = dot * dot, bar2 = c * c * product;
    if (dot2 < bar2 * (1 - 1e-10)) return c > 0;  // |dot| well below |c·√product|
    if (dot2 > bar2 * (1 + 1e-10)) return c < 0;  // well above
  }
  return dot < c * std::sqrt(product);
}

}  // namespace

bool warp_exceeds(const std::array<Point3, 4>& q, double cos_max_warp) {
  return warp_exceeds(quad_splits(q), cos_max_warp);
}

bool warp_exceeds(const QuadSplits& splits, double cos_max_warp) {
  for (int k = 0; k < 2; ++k) {                       // the splits along q0–q2 and along q1–q3, as warp_deg
    const Point3 &u = splits.u[k], &v = splits.v[k];  // triangle_normal's, before normalising
    const double product = u.squaredNorm() * v.squaredNorm();  // √product > 0: both normals nonzero
    if (product > 0 && below_c_root(u.dot(v), cos_max_warp, product)) return true;
  }
  return false;
}

// Both warp_deg and these cosines start from the same unnormalised normals u and v: the cosine here is within a few
// ulps of the cosine of their angle, which warp_deg's atan2 of the normalised normals gives within a few ulps of a
// radian. The bar is 1e-12 above the cosine of the maximum less 1e-9 rad: a quad whose split cosines are all above it
// has a smaller warp_deg. Squared lengths far from under- and overflow only (else the long way).
bool WarpMaximum::may_exceed(const QuadSplits& splits) const {
  constexpr double kSmallest = 1e-280, kLargest = 1e280;
  for (int k = 0; k < 2; ++k) {  // the splits along q0–q2 and along q1–q3, as warp_deg
    const Point3 &u = splits.u[k], &v = splits.v[k];
    const double uu = u.squaredNorm(), vv = v.squaredNorm();
    if (!(uu >= kSmallest && uu <= kLargest && vv >= kSmallest && vv <= kLargest) ||
        below_c_root(u.dot(v), cos_bar_, uu * vv))
      return true;
  }
  return false;
}

void WarpMaximum::add(const std::array<Point3, 4>& q) {
  if (cos_bar_ <= 1 && !may_exceed(quad_splits(q))) return;
  add_warp(q);
}

void WarpMaximum::add(const std::array<Point3, 4>& q, const QuadSplits& splits) {
  if (cos_bar_ <= 1 && !may_exceed(splits)) return;
  add_warp(q);
}

void WarpMaximum::add_warp(const std::array<Point3, 4>& q) {
  const double warp = warp_deg(q);
  if (!(warp > max_deg_)) return;  // not more, or not a number
  max_deg_ = warp;
  const double bar = std::cos(std::max(0.0, max_deg_ * std::numbers::pi / 180 - 1e-9)) + 1e-12;
  cos_bar_ = bar <= 1 ? bar : 2;
}

}  // namespace quadify
