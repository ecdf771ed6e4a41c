#include "quadify/surface_projection.hpp"

#include <algorithm>
#include <limits>

namespace quadify {

// Ericson, Real-Time Collision Detection, 5.1.5: by the Voronoi region of p among the corners, edges and face.
Point3 closest_point_on_triangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  const Point3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Point3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Point3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // degenerate (collinear corners): the nearest point of the three edges
    Point3 best = a;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (const auto& [u, w] : {std::pair{a, b}, {b, c}, {c, a}}) {
      const auto [d2_edge, t] = segment_distance2(p, u, w);
      if (d2_edge < best_d2) {
        best_d2 = d2_edge;
        best = u + t * (w - u);
      }
    }
    return best;
  }
  return a + (vb / sum) * ab + (vc / sum) * ac;
}

SurfaceProjection::SurfaceProjection(const std::vector<Point3>& vertices,
                                     const std::vector<std::array<Index, 3>>& triangles,
                                     const std::vector<std::array<int32_t, 3>>& neighbours)
    : vertices_(vertices), triangles_(triangles), neighbours_(neighbours) {}

SurfaceProjection::Hit SurfaceProjection::project(const Point3& p, Index near) const {
  Hit best{p, near};
  double best_d2 = std::numeric_limits<double>::infinity();
  std::vector<Index> ring, next, seen;
  for (int restart = 0; restart <= kRestarts; ++restart) {
    const Index start = best.triangle;
    ring.assign(1, start);
    seen.assign(1, start);
    bool best_on_last_step = false;
    for (int step = 0; step <= kRing && !ring.empty(); ++step) {
      next.clear();
      for (Index t : ring) {
        const auto& tri = triangles_[t];
        const Point3 q = closest_point_on_triangle(p, vertices_[tri[0]], vertices_[tri[1]], vertices_[tri[2]]);
        const double d2 = (q - p).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = {q, t};
          best_on_last_step = step == kRing && t != start;
        }
        if (step == kRing) continue;
        for (int32_t nb : neighbours_[t]) {
          if (nb == kNone || std::find(seen.begin(), seen.end(), static_cast<Index>(nb)) != seen.end()) continue;
          seen.push_back(static_cast<Index>(nb));
          next.push_back(static_cast<Index>(nb));
        }
      }
      ring.swap(next);
    }
    if (!best_on_last_step) break;
  }
  return best;
}

}  // namespace quadify
