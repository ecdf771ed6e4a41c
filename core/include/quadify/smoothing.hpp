// Moving interior nodes toward the centre of their neighbours; boundary nodes never move.
#pragma once

#include "quadify/control.hpp"
#include "quadify/field/surface_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/surface_projection.hpp"

namespace quadify {

// kLaplacian: the paper's plain smoothing (each node to the mean of the nodes it shares an edge with).
// kGuarded: a move is kept only where no incident element inverts and the worst quality of the star (its smallest
// scaled Jacobian) stays at least kGuardedQualityFloor or, where it was below that already, does not drop; otherwise it
// is halved, then dropped.
enum class SmoothingMethod { kLaplacian, kGuarded };
// The sine of a 30° corner. A floor rather than "the worst may not drop": that rule also stops the moves that square a
// star up at the price of its best-shaped element, and an all-quad split's stars are a parent's shape four times over.
constexpr double kGuardedQualityFloor = 0.5;

// What keeps the vertices of a surface mesh on the surface while they move: every position tried is put back on
// the input triangles (SurfaceProjection, searched from the vertex's host triangle), a face is judged by its
// corners' turn about the normal of its source triangles (so that a fold shows), and the nodes of feature edges
// (where those normals differ by more than max_dihedral_deg) stay fixed like those of tagged edges.
struct SurfaceConstraint {
  const SurfaceProjection* projection = nullptr;
  std::vector<Index> host;           // per vertex: an input triangle at or near it; smoothing updates it
  std::vector<Point3> face_normals;  // per face (the quads, then the triangles): unit normal of its sources
  double max_dihedral_deg = 30;
};

// The constraint for a mesh made from `input` (its faces' quad_sources / triangle_sources name input triangles).
SurfaceConstraint surface_constraint(const QuadMesh& mesh, const TriMesh& input, const SurfaceProjection& projection,
                                     double max_dihedral_deg);

// Returns false if cancelled (the mesh then holds the last finished iteration).
// Nodes on tagged edges and region borders stay fixed too. With `surface` (a mesh off the plane), as it says.
// On up to `threads` threads (0: all cores), the same result on any number: kGuarded moves the nodes in classes, no
// two nodes of one class on a common face, one class after the other (a Gauss–Seidel sweep in that order).
bool smooth(QuadMesh& mesh, int iterations, SmoothingMethod method, const RunControl& control = {},
            SurfaceConstraint* surface = nullptr, int threads = 1);

// After guarded smoothing of a planar mesh (remesh's, in convert): every vertex smoothing may move whose quads are not
// all near square (e_g above 0.01) is moved by remesh's pattern search (descend_on_quads) to lower its quads' summed
// 0.8·e_g + 0.2·e_d, e_d against `field` read where the metrics read it for each quad, in ten sweeps, each after the
// first over the vertices whose quads have moved. A step keeps every quad around the vertex strictly convex and every
// leftover triangle counter-clockwise, its quads' worst e_g at most max(as it was, 0.3) and their least scaled Jacobian
// at least min(as it was, kGuardedQualityFloor). Stops between sweeps once `control` is cancelled. On up to `threads`
// threads (0: all cores), the same result on any number. How many searches moved their vertex.
size_t descend_on_smoothed_quads(QuadMesh& mesh, const FieldView& field, const RunControl& control = {},
                                 int threads = 1);

}  // namespace quadify
