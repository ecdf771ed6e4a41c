#include "quadify/field/direction_field.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <utility>

#include "grid_cell.hpp"

namespace quadify {
namespace {

// (cos θ, sin θ) → (cos 4θ, sin 4θ) without trigonometry.
Point2 encode_cross(const Point2& unit) { return cross_times_length4(unit); }

// |v| by hypot: a value of 1e-180 squares to zero. The planar path's, bit for bit.
double length_hypot(const Point2& v) { return std::hypot(v.x(), v.y()); }

// Half of the angle of a nonzero vector v of length `v_length` (length(v), which the caller has), as a unit vector
// with angle in (−π/2, π/2].
template <double (*length)(const Point2&)>
Point2 half_angle(const Point2& v, double v_length) {
  const Point2 u = v / v_length;
  const Point2 bisector(1 + u.x(), u.y());
  const double n = length(bisector);
  return n > 1e-12 ? Point2(bisector / n) : Point2(0, 1);
}

Point2 encode(const Point2& unit, Averaging averaging) {
  return averaging == Averaging::kCross ? encode_cross(unit) : unit;
}

// `scale` is what |value| would be without cancellation; a value far below it has no direction.
template <double (*length)(const Point2&) = length_hypot>
Point2 decode(const Point2& value, double scale, Averaging averaging) {
  const double n = length(value);
  if (!(n > 1e-9 * scale) || n == 0) return Point2::Zero();
  if (averaging == Averaging::kPaper) return value / n;
  const Point2 half = half_angle<length>(value, n);
  return half_angle<length>(half, length(half));
}

}  // namespace

DirectionField DirectionField::from_grid(const DirectionGrid& grid, Averaging averaging) {
  DirectionField field;
  field.spec_ = grid.spec;
  field.averaging_ = averaging;
  field.values_.reserve(grid.directions.size());
  for (const Point2& d : grid.directions) field.values_.push_back(encode(d.normalized(), averaging));
  field.weights_.assign(field.values_.size(), 1.0);
  field.remember_uniform();
  return field;
}

// Near a uniform grid's value v, decode() is a function of d's bit pattern alone: every entry is decode() of the very
// doubles that read it, so a hit gives what decoding d would (the threshold passes for all of them: |v| is far
// above 1e-9 and the weights are 1, so that a scale within ulps of 1 cannot change it).
void DirectionField::remember_uniform() {
  near_uniform_.clear();
  if (values_.empty() || mesh_) return;
  const Point2 v = values_[0];
  for (size_t k = 0; k < values_.size(); ++k) {
    if (std::bit_cast<uint64_t>(values_[k].x()) != std::bit_cast<uint64_t>(v.x()) ||
        std::bit_cast<uint64_t>(values_[k].y()) != std::bit_cast<uint64_t>(v.y()) || weights_[k] != 1.0)
      return;
  }
  if (!(length_hypot(v) > 1e-6)) return;
  near_uniform_value_ = v;
  near_uniform_.resize(kNearUniformSide * kNearUniformSide);
  for (int dy = -kNearUniformUlps; dy <= kNearUniformUlps; ++dy) {
    for (int dx = -kNearUniformUlps; dx <= kNearUniformUlps; ++dx) {
      // Bit patterns step with wrap-around (unsigned): at -0.0 a step down is a NaN's pattern, which no finite
      // interpolation gives; the entry is still decode() of the very bits that would read it.
      const Point2 d(std::bit_cast<double>(std::bit_cast<uint64_t>(v.x()) + static_cast<uint64_t>(dx)),
                     std::bit_cast<double>(std::bit_cast<uint64_t>(v.y()) + static_cast<uint64_t>(dy)));
      near_uniform_[(dy + kNearUniformUlps) * kNearUniformSide + dx + kNearUniformUlps] = decode(d, 1.0, averaging_);
    }
  }
}

Point2 DirectionField::direction_at(const Point2& p) const {  // eq. 5
  if (!p.allFinite()) return Point2::Zero();  // no cell to read (and casting NaN to a cell index is undefined)
  if (mesh_) return mesh_direction_at(p);
  if (values_.empty()) return Point2::Zero();  // a default-constructed field has no preference
  const auto [i, s] = detail::grid_cell(p.x(), spec_.origin.x(), spec_.spacing.x(), spec_.nx);
  const auto [j, t] = detail::grid_cell(p.y(), spec_.origin.y(), spec_.spacing.y(), spec_.ny);
  const size_t nx = static_cast<size_t>(spec_.nx);
  const Point2& d00 = values_[j * nx + i];
  const Point2& d10 = values_[j * nx + i + 1];
  const Point2& d01 = values_[(j + 1) * nx + i];
  const Point2& d11 = values_[(j + 1) * nx + i + 1];
  const double w00 = (1 - s) * (1 - t), w01 = (1 - s) * t, w10 = s * (1 - t), w11 = s * t;
  const Point2 d = w00 * d00 + w01 * d01 + w10 * d10 + w11 * d11;
  if (!near_uniform_.empty()) {  // the interpolated value is v to a few ulps: decoded once (remember_uniform)
    // Offsets in ulps, shifted to [0, 2·kNearUniformUlps] when near; unsigned, so that far ones wrap, never overflow.
    constexpr uint64_t kSpan = 2 * kNearUniformUlps;
    const uint64_t dx =
        std::bit_cast<uint64_t>(d.x()) - std::bit_cast<uint64_t>(near_uniform_value_.x()) + kNearUniformUlps;
    const uint64_t dy =
        std::bit_cast<uint64_t>(d.y()) - std::bit_cast<uint64_t>(near_uniform_value_.y()) + kNearUniformUlps;
    if (dx <= kSpan && dy <= kSpan) return near_uniform_[dy * kNearUniformSide + dx];
  }
  const double scale = w00 * weights_[j * nx + i] + w01 * weights_[(j + 1) * nx + i] + w10 * weights_[j * nx + i + 1] +
                       w11 * weights_[(j + 1) * nx + i + 1];
  return decode(d, scale, averaging_);
}

DirectionField DirectionField::from_vertex_values(const TriMesh& mesh, std::vector<Point2> encoded,
                                                  Averaging averaging) {
  return from_vertex_values(TriangleLocator(mesh), std::move(encoded), averaging);
}

DirectionField DirectionField::from_vertex_values(TriangleLocator locator, std::vector<Point2> encoded,
                                                  Averaging averaging) {
  DirectionField field;
  field.averaging_ = averaging;
  field.mesh_ = std::make_shared<const TriangleLocator>(std::move(locator));
  field.values_ = std::move(encoded);
  return field;
}

Point2 DirectionField::mesh_direction_at(const Point2& p) const {
  const TriangleLocator::Location at = mesh_->locate(p);
  if (at.triangle == kNone) return Point2::Zero();
  const auto& tri = mesh_->mesh().triangles[static_cast<size_t>(at.triangle)];
  const Point2 value =
      at.barycentric[0] * values_[tri[0]] + at.barycentric[1] * values_[tri[1]] + at.barycentric[2] * values_[tri[2]];
  return decode(value, 1.0, averaging_);
}

Point2 encode_direction(const Point2& unit, Averaging averaging) { return encode(unit, averaging); }
Point2 decode_direction(const Point2& value, double scale, Averaging averaging) {
  return decode(value, scale, averaging);
}

Point2 decode_direction(const Point2& value, Averaging averaging) { return decode(value, 1.0, averaging); }

Point2 decode_direction_fast(const Point2& value, Averaging averaging) {
  return decode<length_fast>(value, 1.0, averaging);
}

}  // namespace quadify
