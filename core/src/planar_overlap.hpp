// Internal: whether a planar mesh covers some of the plane twice away from its shared edges (validation's checks
// see only across shared edges: a fold there, two triangles on one edge running it the same way).
#pragma once

#include <optional>
#include <string>

#include "quadify/control.hpp"
#include "quadify/mesh.hpp"
#include "quadify/status.hpp"
#include "quadify/validation.hpp"

namespace quadify::detail {

struct OverlapCheck {
  FaultList faults;                     // kOverlappingTriangles at a triangle that overlaps others
  std::optional<TJunction> t_junction;  // the check was skipped: the boundary has this T-junction
  std::string skipped;                  // the check was skipped for another reason (no element ids in it)
  bool cancelled = false;
  bool by_convex_loop = false;  // answered by the shortcut: the boundary is one convex loop (nothing found)
};

// Whether a boundary that is one convex loop, run counter-clockwise, is answered at once (it covers nothing twice:
// the proof is at one_convex_loop in planar_overlap.cpp), or triangulated like any other (for the tests).
enum class ConvexLoopShortcut { kTake, kSkip };

// For a mesh validation found sound, with every triangle counter-clockwise and no fold across a shared edge.
// How many triangles cover a point of the plane changes only across boundary edges (edges of one triangle): by one,
// up on the triangle's side. So the constrained Delaunay triangulation of the boundary edges (exact predicates;
// boundary vertices at one point taken as one) cuts the plane into pieces of constant cover, counted from 0 outside
// the hull; the mesh covers no point twice iff every piece's count is 0 or 1. Two boundary edges that cross are an
// overlap at once; a boundary vertex inside another boundary edge (a T-junction: the mesh does not conform there)
// leaves the pieces undefined, and the check is skipped with the reason.
OverlapCheck check_planar_overlap(const TriMesh& mesh, const EdgeTopology& topology, const RunControl& control,
                                  ConvexLoopShortcut shortcut = ConvexLoopShortcut::kTake);

}  // namespace quadify::detail
