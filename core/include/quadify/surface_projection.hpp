// Closest points on the input surface, for the stages that move or add vertices of a surface mesh (the all-quad
// split's face centres, smoothing): found by a local search from a triangle known to be near, so that a vertex
// never jumps to another sheet of the surface that happens to pass close by.
#pragma once

#include <array>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"

namespace quadify {

// The point of triangle (a, b, c) nearest to p (any dimension; a degenerate triangle gives a point of its edges).
Point3 closest_point_on_triangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c);

class SurfaceProjection {
 public:
  // A copy of the triangles and their neighbours (TriAdjacency::neighbor), so that it outlives the input.
  SurfaceProjection(const std::vector<Point3>& vertices, const std::vector<std::array<Index, 3>>& triangles,
                    const std::vector<std::array<int32_t, 3>>& neighbours);

  struct Hit {
    Point3 point;
    Index triangle = 0;
  };
  // The nearest point to p among the triangles within kRing steps (across edges) of `near`; where the best lies on
  // the ring's last step the search starts again from it, at most kRestarts times. Deterministic (ties: the
  // triangle reached first).
  Hit project(const Point3& p, Index near) const;

  static constexpr int kRing = 3;
  static constexpr int kRestarts = 8;

 private:
  std::vector<Point3> vertices_;
  std::vector<std::array<Index, 3>> triangles_;
  std::vector<std::array<int32_t, 3>> neighbours_;
};

}  // namespace quadify
