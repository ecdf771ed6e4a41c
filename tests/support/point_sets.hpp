// Point sets (with segments) for the triangulation's tests and benchmark (core/src/retriangulate/cdt.*).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"

namespace quadify::testing {

struct PointSet {
  std::vector<Point2> points;
  std::vector<std::array<Index, 2>> segments;  // pairs of point indices
};

// n points uniform in the unit square; deterministic for a seed on every machine.
PointSet random_point_set(size_t n, uint32_t seed);
// About n points of a square lattice in the unit square: cocircular by the thousand (every cell's corners).
PointSet lattice_point_set(size_t n);
// What remesh makes of a uniform field: the unit square's boundary at spacing h = 1/√n, its points joined in order
// by segments, and inside it a lattice of spacing h turned by `degrees`, kept h/2 from the boundary (nearly
// cocircular everywhere once rounded).
PointSet turned_lattice_in_square(size_t n, double degrees);

}  // namespace quadify::testing
