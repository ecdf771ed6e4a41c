// Before scoring, the input triangulation itself may be changed so that its triangles pair into field-aligned quads
// (issue 13): the paper's Table 2 shows that the triangulation, not the pairing, limits the quads' quality.
//   kFlip    flips interior edges, keeping every vertex where it is (flip.cpp);
//   kRemesh  places new interior vertices along the field and triangulates them (planar meshes; remesh.cpp).
// Both keep every boundary vertex and edge, tagged edge, feature edge and region border of the input, so that the
// result still conforms to its neighbouring parts. The pipeline then converts the result as it would an input; the
// element sources refer to its triangles, which the result carries (ConvertResult::retriangulated).
#pragma once

#include <cstddef>
#include <span>

#include "quadify/control.hpp"
#include "quadify/field/surface_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/pairing.hpp"
#include "quadify/status.hpp"

namespace quadify {

enum class Retriangulation { kNone, kFlip, kRemesh };

// What the pipeline's retriangulation gives the conversion besides the mesh.
struct RetriangulationStats {
  size_t edges_flipped = 0;   // kFlip: flips made (an edge flipped twice counts twice)
  size_t vertices_added = 0;  // kRemesh: interior vertices placed
};

// What both retriangulations read besides the mesh and the field.
struct RetriangulationContext {
  double weight = 0.5;                  // a of eq. 8: how the quads a flip makes possible are scored
  double max_dihedral_deg = 30;         // a surface's edges sharper than this are feature edges: never flipped
  int threads = 0;                      // 0: all cores; the result does not depend on it
  const RunControl* control = nullptr;  // cancellation; null: none
  // kFlip: skip the edges whose flip a lower bound of eq. 8 shows cannot gain (flip.cpp); false scores every edge in
  // full, for tests: the flips are the same.
  bool bound_flips = true;
  // kFlip on a planar mesh: the first scores of every quad many at a time on vector lanes (planar_scoring.hpp); false
  // scores them one at a time, for tests: the same bits.
  bool score_in_lanes = true;
  // kRemesh: relax the new points on the quads the triangles pair into (remesh.cpp); false leaves them where the
  // placement put them, for tests of the placement.
  bool relax_on_quads = true;
  // kFlip: the input's id of each of the mesh's triangles (empty: the mesh is numbered as the input); each quad is
  // scored from its pair's triangle first in it, as score_candidates forms it with the same ids.
  std::span<const Index> input_triangle = {};
};

// Flips interior edges of a validated, consistently oriented mesh (`adjacency` is its own) so that its triangles
// pair into quads better aligned with `field` (read as the pipeline reads it). Never flips a boundary edge, a tagged
// edge, a feature edge or a region border, and never makes an inverted or degenerate triangle. Vertices, regions
// (per triangle, carried with it) and tagged edges stay as they are; each new triangle takes the slot of one it
// replaced. Returns kOk with stats.edges_flipped set and `adjacency` that of the flipped mesh (what build_adjacency
// gives, patched: patch_adjacency), or kCancelled with both as they were.
// `scored` (null: not kept): on a planar mesh, on kOk, the figures of the flipped mesh's quads the first scores found
// and no flip changed (ScoredSides, for score_candidates with the same ids and weight on a field read by point);
// empty on a surface.
Status flip_toward_field(TriMesh& mesh, TriAdjacency& adjacency, const FieldView& field,
                         const RetriangulationContext& context, RetriangulationStats& stats,
                         ScoredSides* scored = nullptr);

// A new triangulation of a validated planar mesh (`adjacency` is its own): every boundary vertex and edge, tagged
// edge and region border of the input kept exactly (the same coordinates, bit for bit, as the first vertices of
// `out`, in the input's order of those vertices), new interior vertices placed along `field` at the input's local
// edge length, each region triangulated inside its own border (constrained Delaunay, robust predicates).
// Returns kOk with stats.vertices_added set, kCancelled, or kInvalidArgument naming what cannot be remeshed.
Status remesh_along_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldView& field,
                          const RetriangulationContext& context, TriMesh& out, RetriangulationStats& stats);

}  // namespace quadify
