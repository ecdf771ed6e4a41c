// Direction fields: a grid with bilinear interpolation (eq. 5), built from sparse samples (eq. 9)
// or from the domain boundary (§4.4), averaged as plain vectors or as 4-fold crosses.
#pragma once

#include <vector>

#include "quadify/control.hpp"
#include "quadify/mesh.hpp"
#include "quadify/status.hpp"

namespace quadify {

// kPaper sums vectors exactly as eqs. 5 and 9 write them: opposite samples cancel.
// kCross averages (cos 4θ, sin 4θ) and reads back atan2/4: d, −d and d turned 90° are the same alignment.
enum class Averaging { kCross, kPaper };

// Grid point (i, j) sits at origin + (i·spacing.x, j·spacing.y); values are stored row by row (j·nx + i).
struct GridSpec {
  Point origin = Point::Zero();
  Point spacing = Point::Ones();
  int nx = 0, ny = 0;
};

struct DirectionGrid {
  GridSpec spec;
  std::vector<Point> directions;  // nx·ny vectors, nonzero and finite
};

struct FieldSamples {
  std::vector<Point> points;
  std::vector<Point> directions;  // one nonzero vector per point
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

  // Unit direction at p (eq. 5; points outside the grid clamp to the nearest cell);
  // zero where the averaged field vanishes: |sum| at most 1e-9 of the sum of the weights (samples that
  // cancel, as opposite vectors do in kPaper mode and crosses 45° apart do in kCross mode).
  Point direction_at(const Point& p) const;

  Averaging averaging() const { return averaging_; }
  const GridSpec& spec() const { return spec_; }
  // The stored grid values: plain vectors (kPaper) or (cos 4θ, sin 4θ)-encoded sums (kCross).
  const std::vector<Point>& encoded_values() const { return values_; }

 private:
  GridSpec spec_;
  Averaging averaging_ = Averaging::kCross;
  std::vector<Point> values_;
  std::vector<double> weights_;  // per grid point, |value| had no sample cancelled another
};

// Faults of a user grid or sample set (kMalformedGrid, kNonFinite*, kZeroFieldVector), added to `faults`.
void check_grid(const DirectionGrid& grid, FaultList& faults);
void check_samples(const FieldSamples& samples, FaultList& faults);

// A grid over the mesh's bounding box with cells about two mean edge lengths wide, at most
// `max_points_per_axis` points along each axis (and at least 2).
GridSpec choose_grid(const TriMesh& mesh, int max_points_per_axis = 128);

// §4.4: one sample at the midpoint of each boundary edge, along the edge's tangent.
FieldSamples boundary_samples(const TriMesh& mesh, const TriAdjacency& adjacency);

}  // namespace quadify
