// Internal: new interior points of a planar domain placed along a direction field, for remesh_along_field
// (remesh.cpp). A frontal lattice in the field's L∞ metric (Remacle et al., IJNME 2013; the square packing of the
// paper's ref. [23] without its relaxation): points step h along the field's cross directions ±u, ±v from the
// points already placed, a candidate kept when it lies inside the domain, at least kSegmentClearance·h from every
// kept segment and at least kSpacing·h (L∞ in the field's frame there) from every other point; then relaxed toward
// the lattice their neighbours in a triangulation of them say they lie on (where fronts meet, and where h changes).
// Last, once triangulated for good and paired, relaxed on the quads they form (relax_on_quads).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/field/surface_field.hpp"
#include "quadify/mesh.hpp"

namespace quadify::detail {

// What the placement reads: the input (planar, validated) and its adjacency, the field as the pipeline reads it, the
// input's vertices that are kept and the kept edges between them (input numbering).
struct PlacementInput {
  const TriMesh& mesh;
  const TriAdjacency& adjacency;
  const FieldView& field;
  std::span<const Index> kept;                     // the kept vertices, each once
  std::span<const std::array<Index, 2>> segments;  // kept edges (boundary, tagged, region border)
  const RunControl* control = nullptr;
  int threads = 0;  // 0: all cores; the points do not depend on it
};

// The target edge length at each input vertex: the mean over its triangles of the mean of their two shorter sides
// (the legs of a right triangle, the side of an equilateral one: the spacing of the input's boundary vertices,
// which the lattice grown from them keeps; 1 on a grid of unit squares cut by diagonals).
std::vector<double> vertex_target_lengths(const TriMesh& mesh);

// The target lengths `h` (per input vertex) made patches of one length where they change across the domain: where the
// 90th percentile of h exceeds √2 times its 10th, every vertex's length but the kept ones' becomes h_ref·√2^k, k the
// nearest integer to log_√2(h/h_ref), h_ref the median length of the kept vertices (of all, if none is kept); a
// near-uniform h is returned as it is. A front stepped with lengths that change along its rows tilts them by about
// that change per row (the graded squares' skew, docs/QUALITY.md); stepped with one length, its rows stay level.
std::vector<double> quantized_target_lengths(std::vector<double> h, std::span<const Index> kept);

// The step of a front's new point where the target length grades and the fronts come from the boundary: `from`, the
// step of the point it was stepped from, doubled while `target` is at least 1.7 times it and halved while it is at
// least 1.2 times `target` (so within (target / 1.7, 1.2·target): a window wider than 2, which some from·2^k always
// meets). A column keeps its spacing across the patches of the quantized length that the window covers, so that the
// rows stepped from it make squares with it; where the step halves, the spacing test lets a column in between (and
// where it doubles, drops every other one). Both positive.
double front_step(double from, double target);

// The clearance (of h) a new point keeps from a kept segment running `along` (nonzero), the field's arm u there (unit):
// 0.5 where the segment runs along the field's cross (within 10°), falling linearly with the angle to 0.3 at 45°.
double segment_clearance(const Point2& along, const Point2& u);

// New points of the domain, none of them a kept vertex, in a deterministic order.
class PointPlacement {
 public:
  explicit PointPlacement(const PlacementInput& input);  // the input must outlive it
  ~PointPlacement();

  // Places the points: the target length is vertex_target_lengths averaged with the neighbours' a few times; where it
  // changes across the domain, quantized (quantized_target_lengths); where it does not and at least half the kept
  // vertices on kept edges are seeds, the seeds' spacing (each seed's the mean length of its kept edges, every vertex's
  // but the kept ones' the seeds' median); interpolated on the input's triangles. Seeds: the kept vertices whose kept
  // edges all run along the field (within kAlignedDegrees), stepped from first; then, while some input vertex could
  // still be accepted, that vertex (a part of the domain or a gap no front reached). Each point steps its own length;
  // where the length changes and at least 9 in 10 of the kept vertices on kept edges are seeds, each new point's
  // length is front_step of the length of the point it was stepped from and its target. False: cancelled.
  bool place();
  // Moves each point toward where its neighbours in `triangles` (a triangulation of the kept vertices, in
  // input.kept's order, then points()) say the field's lattice puts it, a few times, but not a quadtree's corner more
  // than two edges from every point the tree did not place, where the length is near-uniform; then drops the points
  // that came too near another. False: cancelled.
  bool relax(std::span<const std::array<Index, 3>> triangles);
  std::span<const Point2> points() const;
  // Whether place() put the points at a quadtree's corners: the field is one direction throughout, or circular about
  // the centre of the input's box (the tree then in log r and θ about it, its cells around those of a circle of kept
  // vertices about the centre, if there is one).
  bool on_a_quadtree() const;
  // The field's direction (one arm of its cross, unit) where point `point` was placed (the kept vertices in
  // input.kept's order, then points()).
  Point2 direction_of(Index point) const;
  // Adds `points` (at most 4; a seam template's) as new points, all or none: each inside the domain (walked to from
  // where the point near[i] was located), at least `clearance`·h from every kept segment and `spacing`·h (L∞ in the
  // field's frame) from every point and from the others. Whether it did.
  bool insert_points(std::span<const Point2> points, std::span<const Index> near, double clearance, double spacing);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// Seam templates (remesh.cpp): where greedy's pairing of a remesh leaves two triangles near each other, the points
// that make them and the quads between them quads only (each column one front gains over another is a leftover).
//
// The 1:3 template, one coarse side facing three fine ones: q a quad (counter-clockwise), one leftover across its side
// (q[0], q[1]) and the other across (q[2], q[3]). The points halfway from the middle of each of those sides to q's
// centre: triangulated, the hexagon of the three becomes four quads (the leftover beside each point, and q cut in two
// between them). On the hexagon (0,0) (3,0) (3,2) (2,2) (1,2) (0,2), q = (1,2) (0,0) (3,0) (2,2): (1,1) and (2,1).
std::array<Point2, 2> one_to_three_points(const Quad& q);
// The 2:4 template, two coarse cells facing four fine ones, whose vertices hang on the coarse cells' sides: of a
// pentagon p (a leftover and a quad, counter-clockwise) whose side (p[0], p[1]) it shares with the other pentagon,
// the hanging vertex is the one of p[2], p[4] whose sides turn least there (an angle of at least `hanging_degrees`;
// none: nullopt); the point is halfway from it to the middle of p's side opposite it. With the middle of (p[0],
// p[1]), the two pentagons' points make the octagon six quads. On the cell (-1,0) (0,0) (0,0.75) (0,1.5) (-1,1.5)
// with (0,0.75) hanging and side ((0,1.5), (-1,1.5)) shared: (-0.5, 0.75).
std::optional<Point2> two_to_four_point(const std::array<Point2, 5>& p, double hanging_degrees);

// Remesh's last step: the new points relaxed on the quads the triangles pair into. Moves the vertices of `mesh` from
// `first_free` on (the ones before never move, not a bit) `passes` times, each time all at once (Jacobi) toward the
// mean of two targets: the mean of its neighbours across the sides of the faces of `paired` (a pairing of `mesh`: its
// quads and leftover triangles in mesh's vertex numbers; only their corners are read, the positions are mesh's),
// which squares the quads up, and the mean over its quads of where
// each quad's other three corners put it for a square along the field's cross (`direction`: unit, one arm of it, per
// vertex) fitted to them, which turns them to the field. Keeps the connectivity: where a move would leave a triangle of
// `mesh` clockwise or near collinear, or a quad of `paired` not strictly convex, the moves of its corners are halved,
// three times, then not made. On up to `threads` threads (0: all cores), the same result on any number. How many moves
// the passes made.
size_t relax_on_quads(TriMesh& mesh, size_t first_free, const QuadMesh& paired, std::span<const Point2> direction,
                      int passes, int threads);

}  // namespace quadify::detail
