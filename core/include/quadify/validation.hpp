// Input validation: every fault of a mesh or option set, found before any work is done.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/mesh.hpp"
#include "quadify/status.hpp"

namespace quadify {

// Relative tolerance for zero-area triangles: |2·area| <= kZeroAreaTolerance · (longest edge)².
constexpr double kZeroAreaTolerance = 1e-12;
// The lengths a triangle's longest edge may have. The scores multiply up to three lengths (eq. 6's radii), which
// must stay well inside a double: beyond these the figures would overflow or underflow, so the mesh is refused
// with a fault that says to rescale it (coordinates of 1e308 are finite, but their differences are not).
constexpr double kMinEdgeLength = 1e-100;
constexpr double kMaxEdgeLength = 1e100;

// A vertex inside an edge of the boundary (the mesh does not conform there: the edge's triangle meets two).
struct TJunction {
  Index vertex, from, to;  // the edge from → to
};

struct MeshCheck {
  Status status;
  TriAdjacency adjacency;  // built on the way, valid when status is ok
  bool planar = true;      // every vertex at one z (surface.hpp's is_planar): the stages read (x, y)
  // Planar: clockwise triangles turned counter-clockwise; a surface: triangles turned to agree with their
  // component's majority.
  size_t reoriented = 0;
  size_t unused_vertices = 0;  // vertices no triangle uses (kept, but reported)
  // Planar: why the mesh could not be checked for overlaps away from its shared edges, if it could not (reported
  // as a warning): a T-junction on its boundary, or another reason.
  std::optional<TJunction> t_junction;
  std::string overlap_unchecked;
};

// Checks the mesh for every fault of FaultKind and orients its triangles in place (planar: counter-clockwise; a
// surface: consistently per connected component, see MeshCheck::reoriented).
// On a non-ok status the mesh may be partly reoriented and must not be used.
// Runs on up to `threads` threads (0: all cores); the result does not depend on it.
MeshCheck validate_and_orient(TriMesh& mesh, const RunControl& control = {}, int threads = 0);

}  // namespace quadify
