#include "quadify/field/field_options.hpp"

#include <string>

#include "quadify/field/boundary.hpp"
#include "quadify/field/grid.hpp"
#include "quadify/field/harmonic.hpp"
#include "quadify/field/samples.hpp"
#include "quadify/field/surface_harmonic.hpp"
#include "quadify/option_names.hpp"

namespace quadify {
namespace {

constexpr int kMinGridPoints = 2, kMaxGridPointsPerAxis = 4096;

// kDirection on a planar mesh: the (x, y) of the direction, everywhere.
Status planar_direction_field(const Point3& direction, Averaging averaging, DirectionField& out) {
  const Point2 d = xy(direction);
  if (!(d.squaredNorm() > 0)) {
    FaultList faults;
    faults.add(
        FaultKind::kZeroFieldVector, -1,
        "field.uniform: the direction (0, 0, z) is normal to the plane of the mesh, so it has no direction in it");
    return faults.to_status();
  }
  DirectionGrid grid;
  grid.spec.nx = grid.spec.ny = 2;
  grid.directions.assign(4, d);
  out = DirectionField::from_grid(grid, averaging);
  return Status::ok();
}

Status planar_field_on_surface(FieldSource source, const std::string& why) {
  FaultList faults;
  faults.add(FaultKind::kPlanarFieldOnSurface, -1,
             "field: the " + std::string(option_name(source)) + " field " + why +
                 "; this mesh is a surface in 3D (its vertices are not all at one z)");
  return faults.to_status();
}

// Eq. 9 at the vertices of a surface (samples.hpp) from `points` and `directions`.
Status surface_samples_field(const TriMesh& mesh, const std::vector<Point3>& points,
                             const std::vector<Point3>& directions, const FieldOptions& fo, const RunControl& control,
                             int threads, SurfaceField& out) {
  out = {SurfaceField::At::kVertex, fo.averaging, {}, {}};
  return samples_at_vertices(mesh, points, directions, fo.averaging, out.values, control, threads);
}

Status surface_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldOptions& fo,
                     const SurfaceFieldContext& context, const RunControl& control, int threads, SurfaceField& out) {
  switch (fo.source) {
    case FieldSource::kDirection:
      out = {SurfaceField::At::kTriangle, fo.averaging, std::vector<Point3>(mesh.triangles.size(), fo.direction), {}};
      return Status::ok();
    case FieldSource::kGrid:
      return planar_field_on_surface(fo.source, "is a grid in the plane");
    case FieldSource::kSamples: {
      if (fo.samples.z.empty() && !fo.samples.points.empty()) {
        return planar_field_on_surface(fo.source, "has samples without z (give lines x,y,z,dx,dy,dz)");
      }
      std::vector<Point3> points, directions;
      for (size_t k = 0; k < fo.samples.points.size(); ++k) {
        points.push_back(fo.samples.point3(k));
        directions.push_back(fo.samples.direction3(k));
      }
      return surface_samples_field(mesh, points, directions, fo, control, threads, out);
    }
    case FieldSource::kBoundary:
    case FieldSource::kBoundaryIdw: {
      std::vector<Point3> points, directions;
      surface_boundary_samples(mesh, adjacency, context.max_dihedral_deg, points, directions, threads,
                               context.feature_edges);
      if (points.empty()) {
        FaultList faults;
        faults.add(FaultKind::kBadOption, -1,
                   "field: the " + std::string(option_name(fo.source)) +
                       " field needs boundary or feature edges, and this closed smooth surface has none (give a "
                       "direction, samples or an attached field)");
        return faults.to_status();
      }
      return surface_samples_field(mesh, points, directions, fo, control, threads, out);
    }
    case FieldSource::kBoundaryLaplace: {
      SurfaceHarmonicOptions harmonic;
      harmonic.averaging = fo.averaging;
      harmonic.max_dihedral_deg = context.max_dihedral_deg;
      out = {SurfaceField::At::kVertex, fo.averaging, {}, {}};
      return surface_harmonic_field(mesh, adjacency, harmonic, control, out.values);
    }
    case FieldSource::kAttached: {
      const bool tensor = fo.attached.kind == AttachedField::Kind::kTensor;
      out = {fo.attached.at, tensor ? Averaging::kCross : fo.averaging, {}, {}};
      std::vector<std::string> ignored;
      const Status status = attached_field_values(mesh, fo.attached, out.values,
                                                  context.warnings != nullptr ? *context.warnings : ignored);
      if (status.is_ok() && tensor && out.at == SurfaceField::At::kVertex) {
        out.tensors = attached_tensors(fo.attached);  // interpolated as tensors between vertices
      }
      return status;
    }
  }
  return {StatusCode::kInternal, "field: unknown source"};
}

}  // namespace

bool is_planar_only(FieldSource source) { return source == FieldSource::kGrid; }

Status build_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldOptions& fo,
                   const RunControl& control, int threads, MeshField& out, const SurfaceFieldContext& context) {
  // Values at the vertices or triangles (an attached field) are a surface field on a planar mesh too: the stages
  // read it in the plane there (FieldView).
  if (!is_planar(mesh.vertices) || fo.source == FieldSource::kAttached) {
    SurfaceField field;
    const Status status = surface_field(mesh, adjacency, fo, context, control, threads, field);
    if (status.is_ok()) out = std::move(field);
    return status;
  }
  DirectionField field;
  const Status status = build_field(mesh, adjacency, fo, control, threads, field);
  if (status.is_ok()) out = std::move(field);
  return status;
}

Status build_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldOptions& fo,
                   const RunControl& control, int threads, DirectionField& out) {
  if (!is_planar(mesh.vertices)) {
    FaultList faults;
    faults.add(FaultKind::kPlanarFieldOnSurface, -1,
               "field: this field is read in the plane, and the mesh is not planar");
    return faults.to_status();
  }
  switch (fo.source) {
    case FieldSource::kDirection: {
      const Status status = planar_direction_field(fo.direction, fo.averaging, out);
      if (!status.is_ok()) return status;
      break;
    }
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
    case FieldSource::kAttached:  // values at the vertices or triangles, not a field of the plane: a MeshField
      return {StatusCode::kUnimplemented, "field: an attached field is read on the mesh (a MeshField), not as a grid"};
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
  if (fo.source == FieldSource::kDirection && !(fo.direction.allFinite() && fo.direction.squaredNorm() > 0)) {
    faults.add(fo.direction.allFinite() ? FaultKind::kZeroFieldVector : FaultKind::kNonFiniteFieldVector, -1,
               "field.uniform: the direction must be finite and nonzero");
  }
}

}  // namespace quadify
