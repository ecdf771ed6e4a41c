#include "quadify/field/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "quadify/geometry.hpp"

namespace quadify {
namespace {

constexpr int kMaxGridPoints = 1 << 24;

}  // namespace

void check_grid(const DirectionGrid& grid, FaultList& faults) {
  const GridSpec& g = grid.spec;
  bool shape_ok = true;
  if (g.nx < 2 || g.ny < 2 || static_cast<int64_t>(g.nx) * g.ny > kMaxGridPoints) {
    faults.add(FaultKind::kMalformedGrid, -1,
               "field.grid: needs 2 … " + std::to_string(kMaxGridPoints) + " points with at least 2 per axis, got " +
                   std::to_string(g.nx) + " × " + std::to_string(g.ny));
    shape_ok = false;
  }
  if (!g.origin.allFinite()) faults.add(FaultKind::kMalformedGrid, -1, "field.grid: origin is not finite");
  if (!g.spacing.allFinite() || !(g.spacing.x() > 0) || !(g.spacing.y() > 0)) {
    faults.add(FaultKind::kMalformedGrid, -1, "field.grid: spacing must be finite and positive on both axes");
  }
  if (shape_ok && grid.directions.size() != static_cast<size_t>(g.nx) * g.ny) {
    faults.add(FaultKind::kMalformedGrid, -1,
               "field.grid: " + std::to_string(grid.directions.size()) + " directions for " + std::to_string(g.nx) +
                   " × " + std::to_string(g.ny) + " grid points");
    return;
  }
  for (size_t k = 0; k < grid.directions.size(); ++k) {
    const Point2& d = grid.directions[k];
    if (!d.allFinite()) {
      faults.add(FaultKind::kNonFiniteFieldVector, static_cast<int64_t>(k),
                 "field.grid: direction at grid point " + std::to_string(k) + " is not finite");
    } else if (d.squaredNorm() == 0) {
      faults.add(FaultKind::kZeroFieldVector, static_cast<int64_t>(k),
                 "field.grid: direction at grid point " + std::to_string(k) + " is zero");
    }
  }
}

GridSpec choose_grid(const TriMesh& mesh, int max_points_per_axis) {
  BoundingBox<Point2> box;
  double edge_sum = 0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Point2 p = xy(mesh.vertices[t[k]]);
      box.add(p);
      edge_sum += (xy(mesh.vertices[t[(k + 1) % 3]]) - p).norm();
    }
  }
  const double mean_edge = edge_sum / (3.0 * std::max<size_t>(mesh.triangles.size(), 1));
  const double cell = 2 * mean_edge;
  const int cap = std::max(2, max_points_per_axis);
  GridSpec spec;
  spec.origin = box.lo;
  const Point2 size = box.size();
  auto points_along = [&](double extent) {
    if (!(cell > 0) || !(extent > 0)) return 2;
    return static_cast<int>(std::clamp(std::ceil(extent / cell) + 1, 2.0, static_cast<double>(cap)));
  };
  spec.nx = points_along(size.x());
  spec.ny = points_along(size.y());
  spec.spacing = Point2(size.x() > 0 ? size.x() / (spec.nx - 1) : 1.0, size.y() > 0 ? size.y() / (spec.ny - 1) : 1.0);
  return spec;
}

}  // namespace quadify
