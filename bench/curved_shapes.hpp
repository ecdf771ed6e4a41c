// The surfaces of issue 9's speed figure: a flat sheet (perturbed_grid's unit cells, `width` a side) bent without
// changing its connectivity or numbering. Shared by curved_speed and surface_stages.
#pragma once

#include <cmath>

#include "quadify/mesh.hpp"

namespace quadify::bench {

// (x, y) of the flat sheet wrapped isometrically a quarter turn around a cylinder along y.
inline TriMesh cylinder(TriMesh mesh, double width) {
  const double radius = width / (M_PI / 2);
  for (Point3& p : mesh.vertices) {
    const double angle = p.x() / radius;
    p = Point3(radius * std::sin(angle), p.y(), radius * (1 - std::cos(angle)));
  }
  return mesh;
}

// z = h·(u² − v²) over the sheet, u and v in [−1, 1], h a quarter of the width.
inline TriMesh saddle(TriMesh mesh, double width) {
  for (Point3& p : mesh.vertices) {
    const double u = 2 * p.x() / width - 1, v = 2 * p.y() / width - 1;
    p.z() = 0.25 * width * (u * u - v * v);
  }
  return mesh;
}

}  // namespace quadify::bench
