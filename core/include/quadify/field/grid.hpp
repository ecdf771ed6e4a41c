// Grids of direction vectors (eq. 5): the checks of a user grid, and the grid the sample fields are built on.
#pragma once

#include "quadify/field/direction_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/status.hpp"

namespace quadify {

// Faults of a user grid (kMalformedGrid, kNonFiniteFieldVector, kZeroFieldVector), added to `faults`.
void check_grid(const DirectionGrid& grid, FaultList& faults);

// A grid over the mesh's bounding box with cells about two mean edge lengths wide, at most
// `max_points_per_axis` points along each axis (and at least 2).
GridSpec choose_grid(const TriMesh& mesh, int max_points_per_axis = 128);

}  // namespace quadify
