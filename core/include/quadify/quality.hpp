// The paper's element scores (eqs. 6 and 7) and the FEM validity measure; the geometry they use is geometry.hpp's.
#pragma once

#include <array>

#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"

namespace quadify {

// Eq. 6: 1 − √2·r/R; 0 for a square, 1 for a non-convex or degenerate quad.
double geometric_irregularity(const Quad& q);
// Eq. 7 with d a unit vector (N × d is d turned +90°); 0 for edges along d or N × d, 1 at 45°.
// A zero d expresses no preference and scores 0.
double directionality_error(const Quad& q, const Point2& d);
// Smallest over the corners of sin(corner angle) with the sign of the turn: 1 for a rectangle, ≤ 0 invalid.
double scaled_jacobian(const Quad& q);
// The same for a triangle, normalised so that an equilateral triangle scores 1.
double triangle_scaled_jacobian(const Point2& a, const Point2& b, const Point2& c);

}  // namespace quadify
