// The paper's element scores (eqs. 6 and 7) and the FEM validity measure; the geometry they use is geometry.hpp's.
#pragma once

#include <algorithm>
#include <array>
#include <limits>

#include "quadify/field/surface_field.hpp"
#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"
#include "quadify/surface.hpp"

namespace quadify {

// Eq. 6 and 7 of one quad, as scoring computed them (pairing.hpp's QuadScore) for the metrics to average.
struct QuadFigures {
  double e_g, e_d;
};

// A quad's sides q_k+1 − q_k and their lengths (in the plane or in space): what the Jacobians and the aspect ratio
// both read, computed once for both where they measure the same quad.
template <typename P>
struct QuadSidesOf {
  std::array<P, 4> side;
  std::array<double, 4> length;
};
template <typename P>
QuadSidesOf<P> quad_sides(const std::array<P, 4>& q) {
  QuadSidesOf<P> s;
  for (int k = 0; k < 4; ++k) {
    s.side[k] = q[(k + 1) % 4] - q[k];
    s.length[k] = s.side[k].norm();
  }
  return s;
}

// Eq. 6: 1 − √2·r/R; 0 for a square, 1 for a non-convex or degenerate quad.
double geometric_irregularity(const Quad& q);
// Eq. 7 with d a unit vector (N × d is d turned +90°); 0 for edges along d or N × d, 1 at 45°.
// A zero d expresses no preference and scores 0.
double directionality_error(const Quad& q, const Point2& d);
// The same two with q's sides given (quad_sides(q)), the same bits: what scoring computes once for both.
double geometric_irregularity(const Quad& q, const QuadSidesOf<Point2>& sides);
double directionality_error(const QuadSidesOf<Point2>& sides, const Point2& d);
// Smallest over the corners of sin(corner angle) with the sign of the turn: 1 for a rectangle, ≤ 0 invalid.
double scaled_jacobian(const Quad& q);
// The same for a triangle, normalised so that an equilateral triangle scores 1.
double triangle_scaled_jacobian(const Point2& a, const Point2& b, const Point2& c);

// ---------------------------------------------------------------------------------------------------------------
// Quads in space, read in their best-fit plane (eq. 6 there; eq. 7 with N the quad's normal)

struct SurfaceQuad {
  std::array<Point3, 4> corners;
  TangentFrame frame;  // quad_frame(corners)
  Quad in_plane;       // the corners in the frame: what the planar measures read
};
SurfaceQuad surface_quad(const std::array<Point3, 4>& corners);
// The same with the corners' splits given (quad_splits(corners)): the same quad, its normal read from them.
SurfaceQuad surface_quad(const std::array<Point3, 4>& corners, const QuadSplits& splits);

// Eq. 7 for a quad made of the triangles t0 = (q0, q1, q3) and t1 = (q1, q2, q3) of the field's mesh (t1 kNone:
// a quad of t0 alone): the field read at the quad's centroid on the one of them the centroid lies in, carried onto
// the quad's plane by the rotation between the normals (FieldView::direction_onto: the figure does not depend on
// which arm of a cross the triangle's frame decodes). A mesh read in the plane is read at the centroid's (x, y).
double directionality_error(const SurfaceQuad& q, const FieldView& field, int32_t t0, int32_t t1);
// That figure in steps, for many quads in turn as FieldView's steps are taken (the same bits; a surface read only,
// !field.is_planar()): where eq. 7 reads the field (the quad's centroid, on the source triangle it lies in), the
// field's read there (FieldView::begin_read, blend, decode), and eq. 7 of what it read.
struct FieldPoint {
  size_t triangle;
  Point3 at;
};
FieldPoint directionality_point(const SurfaceQuad& q, int32_t t0, int32_t t1);
double end_directionality(const SurfaceQuad& q, const FieldView& field, const FieldView::Read& read);
// What end_directionality passes to eq. 7: the read carried onto the plane of `frame` (a quad's) and expressed in it,
// unit; zero where that has no length.
Point2 directionality_tangent(const TangentFrame& frame, const FieldView& field, const FieldView::Read& read);

// Smallest over the corners of the sine of the corner angle, signed by the quad's normal (Newell's): ≤ 0 invalid.
double surface_scaled_jacobian(const std::array<Point3, 4>& q);
// The same with the quad's normal given (a SurfaceQuad's frame.n: polygon_normal(q), or +z for a quad at one z).
double surface_scaled_jacobian(const std::array<Point3, 4>& q, const Point3& n);
// The same with q's sides given (quad_sides(q)).
double surface_scaled_jacobian(const QuadSidesOf<Point3>& sides, const Point3& n);
// The largest angle in degrees between the two triangles of either diagonal split of a quad: 0 when planar.
double warp_deg(const std::array<Point3, 4>& q);
// warp_deg(q) > the angle whose cosine is `cos_max_warp`, without the angles (scoring's test of every candidate): the
// cosine of each split's two unnormalised normals against it. A degenerate split does not warp, as in warp_deg.
bool warp_exceeds(const std::array<Point3, 4>& q, double cos_max_warp);
// The same from q's splits (quad_splits(q)).
bool warp_exceeds(const QuadSplits& splits, double cos_max_warp);
// The largest finite warp_deg of the quads added, bit for bit, computing warp_deg only for a quad that may exceed the
// maximum so far: one whose split cosines (warp_exceeds' unnormalised normals) all clear that maximum's cosine by
// far more than rounding can blur cannot, and most quads of a surface are far flatter than its worst (the metrics).
class WarpMaximum {
 public:
  void add(const std::array<Point3, 4>& q);
  // The same with q's splits given (quad_splits(q)).
  void add(const std::array<Point3, 4>& q, const QuadSplits& splits);
  double value() const { return max_deg_; }

 private:
  bool may_exceed(const QuadSplits& splits) const;
  void add_warp(const std::array<Point3, 4>& q);
  double max_deg_ = 0;
  double cos_bar_ = 2;  // a quad whose split cosines are all at least this does not exceed max_deg_ (> 1: none)
};
// Longest over shortest side: 1 for a square or an equilateral triangle; +inf with a side of length 0. From the
// sides' lengths (side k from p_k to p_k+1), or from the corners.
template <size_t N>
double aspect_ratio(const std::array<double, N>& side_length) {
  double shortest = std::numeric_limits<double>::infinity(), longest = 0;
  for (const double length : side_length) {
    shortest = std::min(shortest, length);
    longest = std::max(longest, length);
  }
  return shortest > 0 ? longest / shortest : std::numeric_limits<double>::infinity();
}
template <size_t N>
double aspect_ratio(const std::array<Point3, N>& p) {
  std::array<double, N> length;
  for (size_t k = 0; k < N; ++k) length[k] = (p[(k + 1) % N] - p[k]).norm();
  return aspect_ratio(length);
}

}  // namespace quadify
