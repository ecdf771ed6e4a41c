// Internal: the two geometric predicates of a Delaunay triangulation, exact in sign (Shewchuk, "Adaptive precision
// floating-point arithmetic and fast robust geometric predicates", 1997: a floating-point filter with a proven error
// bound, and where it cannot decide, the determinant in exact expansion arithmetic). Exact for any finite inputs
// whose products neither overflow nor underflow.
#pragma once

#include "quadify/geometry.hpp"

namespace quadify::detail {

// > 0 if a, b, c turn counter-clockwise, < 0 if clockwise, 0 if collinear (twice the signed area, or a number of
// that sign).
double orient2d(const Point2& a, const Point2& b, const Point2& c);
// > 0 if d lies inside the circle through the counter-clockwise a, b, c, < 0 outside, 0 on it (a number of the
// sign of the lifted determinant).
double incircle(const Point2& a, const Point2& b, const Point2& c, const Point2& d);

// The same signs computed in exact arithmetic always (no filter): the reference the tests compare the filtered ones
// with.
double orient2d_exact(const Point2& a, const Point2& b, const Point2& c);
double incircle_exact(const Point2& a, const Point2& b, const Point2& c, const Point2& d);

}  // namespace quadify::detail
