// Which direction field a conversion uses, and building it: the pipeline's field stage.
#pragma once

#include "quadify/control.hpp"
#include "quadify/field/attached.hpp"
#include "quadify/field/direction_field.hpp"
#include "quadify/field/surface_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/status.hpp"

namespace quadify {

enum class FieldSource {
  kBoundary,         // the recommended boundary-aligned field: today kBoundaryIdw
  kSamples,          // user samples, eq. 9
  kGrid,             // a user grid, eq. 5 only
  kBoundaryIdw,      // §4.4 samples on the domain boundary, averaged by eq. 9
  kBoundaryLaplace,  // harmonic field held to the boundary tangents (harmonic.hpp); samples, if any, pull it
  kAttached,         // values from an earlier analysis, per vertex or triangle (attached.hpp)
  kDirection,        // one constant 3D direction, projected onto each element's tangent plane
};

// Whether a source exists in the plane only (a non-planar mesh given one is a kPlanarFieldOnSurface fault).
bool is_planar_only(FieldSource source);

struct FieldOptions {
  FieldSource source = FieldSource::kBoundary;
  Averaging averaging = Averaging::kCross;
  FieldSamples samples;                // kSamples; kBoundaryLaplace: optional soft constraints
  DirectionGrid grid;                  // kGrid
  AttachedField attached;              // kAttached
  Point3 direction = Point3::UnitX();  // kDirection: finite, nonzero (on a planar mesh: not along z)
  int max_grid_points_per_axis = 128;  // resolution of the grid built from samples (2 … 4096)
  int max_samples_per_cell = 0;        // §4.4 remedy for clustered samples (0: use all)
};

// What a surface's field needs beyond the field options: the feature angle (Options.max_dihedral_deg) and where
// warnings go (an attached field's share of zero values; null: dropped).
struct SurfaceFieldContext {
  double max_dihedral_deg = 30;
  std::vector<std::string>* warnings = nullptr;
  // The mesh's feature edges at max_dihedral_deg (feature_edge_flags, one flag per edge of the adjacency's topology)
  // if the caller has them; null: computed where a field needs them.
  const std::vector<uint8_t>* feature_edges = nullptr;
};

// The direction field the options describe, on a validated mesh (the pipeline's field stage, for callers
// that need the same field, e.g. to draw it): a DirectionField on a planar mesh (is_planar), a SurfaceField on
// any other, and for an attached field on any mesh (its values stay at the vertices or triangles; a planar mesh
// reads them in the plane). Option faults are not checked here: see check_field_options.
Status build_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldOptions& options,
                   const RunControl& control, int threads, MeshField& out, const SurfaceFieldContext& context = {});
// The same on a planar mesh, for callers that read the field in the plane (a surface: kPlanarFieldOnSurface; an
// attached field, which is no grid: kUnimplemented).
Status build_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldOptions& options,
                   const RunControl& control, int threads, DirectionField& out);

// Faults of the field options alone (resolution, per-cell cap, the grid or samples of the chosen source),
// added to `faults`.
void check_field_options(const FieldOptions& options, FaultList& faults);

}  // namespace quadify
