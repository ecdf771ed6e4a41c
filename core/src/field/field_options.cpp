#include "quadify/field/field_options.hpp"

#include <string>

#include "quadify/field/boundary.hpp"
#include "quadify/field/grid.hpp"
#include "quadify/field/harmonic.hpp"
#include "quadify/field/samples.hpp"

namespace quadify {
namespace {

constexpr int kMinGridPoints = 2, kMaxGridPointsPerAxis = 4096;

}  // namespace

Status build_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldOptions& fo,
                   const RunControl& control, int threads, DirectionField& out) {
  switch (fo.source) {
    case FieldSource::kGrid:
      out = DirectionField::from_grid(fo.grid, fo.averaging);
      break;
    case FieldSource::kSamples:
      out = DirectionField::from_samples(fo.samples, choose_grid(mesh, fo.max_grid_points_per_axis), fo.averaging,
                                         fo.max_samples_per_cell, control, threads);
      break;
    case FieldSource::kBoundary:
    case FieldSource::kBoundaryIdw:
      out = DirectionField::from_samples(boundary_samples(mesh, adjacency),
                                         choose_grid(mesh, fo.max_grid_points_per_axis), fo.averaging,
                                         fo.max_samples_per_cell, control, threads);
      break;
    case FieldSource::kBoundaryLaplace: {
      FaultList sample_faults;
      if (!fo.samples.points.empty() || !fo.samples.directions.empty()) check_samples(fo.samples, sample_faults);
      if (!sample_faults.empty()) return sample_faults.to_status();
      BoundaryFieldOptions laplace;
      laplace.averaging = fo.averaging;
      const Status status = boundary_harmonic_field(mesh, adjacency, fo.samples, laplace, control, out);
      if (!status.is_ok()) return status;
      break;
    }
    case FieldSource::kAttached:  // a surface field (attached.hpp); the pipeline's surface field stage builds it
      return {StatusCode::kUnimplemented, "field: an attached field is a surface field, not a planar grid field"};
  }
  if (control.cancelled && control.cancelled()) return Status::cancelled("cancelled while building the field");
  return Status::ok();
}

void check_field_options(const FieldOptions& fo, FaultList& faults) {
  if (fo.max_grid_points_per_axis < kMinGridPoints || fo.max_grid_points_per_axis > kMaxGridPointsPerAxis) {
    faults.add(FaultKind::kBadOption, -1,
               "field.max_grid_points_per_axis: must be in [2, " + std::to_string(kMaxGridPointsPerAxis) + "], got " +
                   std::to_string(fo.max_grid_points_per_axis));
  }
  if (fo.max_samples_per_cell < 0) {
    faults.add(FaultKind::kBadOption, -1,
               "field.max_samples_per_cell: must be >= 0, got " + std::to_string(fo.max_samples_per_cell));
  }
  if (fo.source == FieldSource::kGrid) check_grid(fo.grid, faults);
  if (fo.source == FieldSource::kSamples) check_samples(fo.samples, faults);
}

}  // namespace quadify
