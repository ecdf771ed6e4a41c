// The direction field every stage reads: a grid with bilinear interpolation (eq. 5), built from sparse samples
// (eq. 9) or given as is, or values at the vertices of a triangle mesh, interpolated linearly on each triangle;
// averaged as plain vectors or as 4-fold crosses. How each kind is built: grid.hpp, samples.hpp, boundary.hpp,
// harmonic.hpp; which one a conversion uses: field_options.hpp.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/field/triangle_locator.hpp"
#include "quadify/mesh.hpp"

namespace quadify {

// kPaper sums vectors exactly as eqs. 5 and 9 write them: opposite samples cancel.
// kCross averages (cos 4θ, sin 4θ) and reads back atan2/4: d, −d and d turned 90° are the same alignment.
enum class Averaging { kCross, kPaper };

// Grid point (i, j) sits at origin + (i·spacing.x, j·spacing.y); values are stored row by row (j·nx + i).
struct GridSpec {
  Point2 origin = Point2::Zero();
  Point2 spacing = Point2::Ones();
  int nx = 0, ny = 0;
};

struct DirectionGrid {
  GridSpec spec;
  std::vector<Point2> directions;  // nx·ny vectors, nonzero and finite
};

// Samples in the plane, or in space when `z` is set (one z per point and per direction: 3D samples for a surface
// mesh). A planar mesh reads them at (x, y).
struct FieldSamples {
  std::vector<Point2> points;
  std::vector<Point2> directions;        // one nonzero vector per point
  std::vector<std::array<double, 2>> z;  // empty (planar samples), or per sample: z of the point, z of the direction

  Point3 point3(size_t k) const { return {points[k].x(), points[k].y(), z.empty() ? 0.0 : z[k][0]}; }
  Point3 direction3(size_t k) const { return {directions[k].x(), directions[k].y(), z.empty() ? 0.0 : z[k][1]}; }
};

class DirectionField {
 public:
  DirectionField() = default;
  // From direction vectors given at the grid points.
  static DirectionField from_grid(const DirectionGrid& grid, Averaging averaging);
  // Eq. 9 at every grid point; at most `max_per_cell` samples of each grid cell are used (0: all).
  // Runs on up to `threads` threads (0: all cores); the values do not depend on it.
  static DirectionField from_samples(const FieldSamples& samples, const GridSpec& spec, Averaging averaging,
                                     int max_per_cell = 0, const RunControl& control = {}, int threads = 0);
  // From values at the vertices of a triangle mesh, one per vertex, encoded as `averaging` encodes them
  // ((cos 4θ, sin 4θ) in kCross, the vector in kPaper) and of length at most about 1; linear on each triangle.
  // Vertices of no triangle are unused.
  static DirectionField from_vertex_values(const TriMesh& mesh, std::vector<Point2> encoded,
                                           Averaging averaging = Averaging::kCross);
  static DirectionField from_vertex_values(TriangleLocator locator, std::vector<Point2> encoded,
                                           Averaging averaging = Averaging::kCross);

  // Unit direction at p (eq. 5; points outside the grid clamp to the nearest cell);
  // zero where the averaged field vanishes: |sum| at most 1e-9 of the sum of the weights (samples that
  // cancel, as opposite vectors do in kPaper mode and crosses 45° apart do in kCross mode).
  // A mesh field interpolates its triangle containing p (points outside the mesh: the nearest triangle's
  // nearest point) and is zero where |value| is at most 1e-9. Zero at a non-finite p. Const and thread-safe.
  Point2 direction_at(const Point2& p) const;

  Averaging averaging() const { return averaging_; }
  const GridSpec& spec() const { return spec_; }
  // The stored grid values: plain vectors (kPaper) or (cos 4θ, sin 4θ)-encoded sums (kCross), eq. 9's sums with
  // weights in units of the grid's cell area (spacing.x·spacing.y / r², so that no mesh scale overflows); for a mesh
  // field, the encoded value per vertex (and spec() is empty).
  const std::vector<Point2>& encoded_values() const { return values_; }
  bool is_mesh_field() const { return mesh_ != nullptr; }

 private:
  Point2 mesh_direction_at(const Point2& p) const;
  void remember_uniform();  // fills near_uniform_ if every grid value is the same

  // A grid whose values are all one v (a uniform field) interpolates to v within a few ulps (four weighted terms,
  // each rounded: 3 ulps at most over a million random points). near_uniform_ holds the decoded direction of every
  // value within kNearUniformUlps ulps of v in x and in y, row by row in y; empty for any other field. A value
  // farther off is decoded as any other.
  static constexpr int kNearUniformUlps = 3, kNearUniformSide = 2 * kNearUniformUlps + 1;

  std::shared_ptr<const TriangleLocator> mesh_;  // mesh fields only; immutable, so copies share it
  GridSpec spec_;
  Averaging averaging_ = Averaging::kCross;
  std::vector<Point2> values_;
  std::vector<double> weights_;  // per grid point, |value| had no sample cancelled another (grid fields)
  Point2 near_uniform_value_ = Point2::Zero();
  std::vector<Point2> near_uniform_;
};

// A unit vector as a field stores it: (cos 4θ, sin 4θ) in kCross, itself in kPaper.
Point2 encode_direction(const Point2& unit, Averaging averaging);
// (p² − q², 2pq) with (p, q) = (x² − y², 2xy) for v = (x, y) = |v|·(cos θ, sin θ): |v|⁴·(cos 4θ, sin 4θ), the cross
// of v's direction before the division by |v|⁴ (which the surface's reads fold into their weights: one quotient and
// no square root). For a unit v, encode_direction's kCross value, bit for bit.
inline Point2 cross_times_length4(const Point2& v) {
  const double p = v.x() * v.x() - v.y() * v.y(), q = 2 * v.x() * v.y();
  return {p * p - q * q, 2 * p * q};
}
// The unit direction of an encoded value (in kCross the representative with angle in (−π/4, π/4]); zero where
// |value| is at most 1e-9·scale, `scale` being what |value| would be had nothing cancelled.
Point2 decode_direction(const Point2& value, double scale, Averaging averaging);
// The unit direction of an encoded value (a sum of encode_direction's of total weight about 1); zero where
// |value| is at most 1e-9.
Point2 decode_direction(const Point2& value, Averaging averaging);
// The same to a few ulps, with length_fast for hypot (the surface path's; the planar path stays on hypot, bit for bit).
Point2 decode_direction_fast(const Point2& value, Averaging averaging);

}  // namespace quadify
