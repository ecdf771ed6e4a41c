#include "quadify/field/direction_field.hpp"

#include <cmath>
#include <utility>

#include "grid_cell.hpp"

namespace quadify {
namespace {

// (cos θ, sin θ) → (cos 4θ, sin 4θ) without trigonometry.
Point encode_cross(const Point& unit) {
  const double c2 = unit.x() * unit.x() - unit.y() * unit.y(), s2 = 2 * unit.x() * unit.y();
  return {c2 * c2 - s2 * s2, 2 * c2 * s2};
}

// Half of the angle of a nonzero vector, as a unit vector with angle in (−π/2, π/2]. (hypot, not norm(): a
// value of 1e-180 squares to zero.)
Point half_angle(const Point& v) {
  const Point u = v / std::hypot(v.x(), v.y());
  const Point bisector(1 + u.x(), u.y());
  const double n = std::hypot(bisector.x(), bisector.y());
  return n > 1e-12 ? Point(bisector / n) : Point(0, 1);
}

Point encode(const Point& unit, Averaging averaging) {
  return averaging == Averaging::kCross ? encode_cross(unit) : unit;
}

// `scale` is what |value| would be without cancellation; a value far below it has no direction.
Point decode(const Point& value, double scale, Averaging averaging) {
  const double n = std::hypot(value.x(), value.y());
  if (!(n > 1e-9 * scale) || n == 0) return Point::Zero();
  return averaging == Averaging::kCross ? half_angle(half_angle(value)) : Point(value / n);
}

}  // namespace

DirectionField DirectionField::from_grid(const DirectionGrid& grid, Averaging averaging) {
  DirectionField field;
  field.spec_ = grid.spec;
  field.averaging_ = averaging;
  field.values_.reserve(grid.directions.size());
  for (const Point& d : grid.directions) field.values_.push_back(encode(d.normalized(), averaging));
  field.weights_.assign(field.values_.size(), 1.0);
  return field;
}

Point DirectionField::direction_at(const Point& p) const {  // eq. 5
  if (!p.allFinite()) return Point::Zero();  // no cell to read (and casting NaN to a cell index is undefined)
  if (mesh_) return mesh_direction_at(p);
  if (values_.empty()) return Point::Zero();  // a default-constructed field has no preference
  const auto [i, s] = detail::grid_cell(p.x(), spec_.origin.x(), spec_.spacing.x(), spec_.nx);
  const auto [j, t] = detail::grid_cell(p.y(), spec_.origin.y(), spec_.spacing.y(), spec_.ny);
  const size_t nx = static_cast<size_t>(spec_.nx);
  const Point& d00 = values_[j * nx + i];
  const Point& d10 = values_[j * nx + i + 1];
  const Point& d01 = values_[(j + 1) * nx + i];
  const Point& d11 = values_[(j + 1) * nx + i + 1];
  const double w00 = (1 - s) * (1 - t), w01 = (1 - s) * t, w10 = s * (1 - t), w11 = s * t;
  const Point d = w00 * d00 + w01 * d01 + w10 * d10 + w11 * d11;
  const double scale = w00 * weights_[j * nx + i] + w01 * weights_[(j + 1) * nx + i] + w10 * weights_[j * nx + i + 1] +
                       w11 * weights_[(j + 1) * nx + i + 1];
  return decode(d, scale, averaging_);
}

DirectionField DirectionField::from_vertex_values(const TriMesh& mesh, std::vector<Point> encoded,
                                                  Averaging averaging) {
  return from_vertex_values(TriangleLocator(mesh), std::move(encoded), averaging);
}

DirectionField DirectionField::from_vertex_values(TriangleLocator locator, std::vector<Point> encoded,
                                                  Averaging averaging) {
  DirectionField field;
  field.averaging_ = averaging;
  field.mesh_ = std::make_shared<const TriangleLocator>(std::move(locator));
  field.values_ = std::move(encoded);
  return field;
}

Point DirectionField::mesh_direction_at(const Point& p) const {
  const TriangleLocator::Location at = mesh_->locate(p);
  if (at.triangle == kNone) return Point::Zero();
  const auto& tri = mesh_->mesh().triangles[static_cast<size_t>(at.triangle)];
  const Point value =
      at.barycentric[0] * values_[tri[0]] + at.barycentric[1] * values_[tri[1]] + at.barycentric[2] * values_[tri[2]];
  return decode(value, 1.0, averaging_);
}

Point encode_direction(const Point& unit, Averaging averaging) { return encode(unit, averaging); }
Point2 decode_direction(const Point2& value, double scale, Averaging averaging) {
  return decode(value, scale, averaging);
}

}  // namespace quadify
