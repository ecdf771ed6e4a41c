// Geometry of triangles and quads, and the paper's element scores: one place for all of it.
#pragma once

#include <array>

#include "quadify/mesh.hpp"

namespace quadify {

using Quad = std::array<Point, 4>;  // corners in counter-clockwise order

double cross(const Point& a, const Point& b);                                 // z of a × b
double triangle_signed_area(const Point& a, const Point& b, const Point& c);  // > 0 counter-clockwise
double circumradius(const Point& a, const Point& b, const Point& c);          // +inf for collinear points
// Radius of the circle tangent to the lines ab, bc and cd with its centre on the left of all three
// (the inner side of a counter-clockwise polygon); <= 0 or NaN where no such circle exists.
double tangent_circle_radius(const Point& a, const Point& b, const Point& c, const Point& d);

bool is_strictly_convex(const Quad& q);
Point quad_centroid(const Quad& q);  // area centroid; the vertex mean if the area is zero

// Eq. 6: 1 − √2·r/R; 0 for a square, 1 for a non-convex or degenerate quad.
double geometric_irregularity(const Quad& q);
// Eq. 7 with d a unit vector (N × d is d turned +90°); 0 for edges along d or N × d, 1 at 45°.
// A zero d expresses no preference and scores 0.
double directionality_error(const Quad& q, const Point& d);
// Smallest over the corners of sin(corner angle) with the sign of the turn: 1 for a rectangle, ≤ 0 invalid.
double scaled_jacobian(const Quad& q);
// The same for a triangle, normalised so that an equilateral triangle scores 1.
double triangle_scaled_jacobian(const Point& a, const Point& b, const Point& c);

}  // namespace quadify
