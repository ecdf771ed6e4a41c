// Internal: new interior points of a planar domain placed along a direction field, for remesh_along_field
// (remesh.cpp). A frontal lattice in the field's L∞ metric (Remacle et al., IJNME 2013; the square packing of the
// paper's ref. [23] without its relaxation): points step h along the field's cross directions ±u, ±v from the
// points already placed, a candidate kept when it lies inside the domain, at least kSegmentClearance·h from every
// kept segment and at least kSpacing·h (L∞ in the field's frame there) from every other point; then relaxed toward
// the lattice their neighbours in a triangulation of them say they lie on (where fronts meet, and where h changes).
#pragma once

#include <array>
#include <memory>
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

// New points of the domain, none of them a kept vertex, in a deterministic order.
class PointPlacement {
 public:
  explicit PointPlacement(const PlacementInput& input);  // the input must outlive it
  ~PointPlacement();

  // Places the points: the target length is vertex_target_lengths averaged with the neighbours' a few times and
  // interpolated on the input's triangles. Seeds: the kept vertices whose kept edges all run along the field
  // (within kAlignedDegrees), stepped from first; then, while some input vertex could still be accepted, that
  // vertex (a part of the domain or a gap no front reached). False: cancelled.
  bool place();
  // Moves each point toward where its neighbours in `triangles` (a triangulation of the kept vertices, in
  // input.kept's order, then points()) say the field's lattice puts it, a few times; then drops the points that came
  // too near another. False: cancelled.
  bool relax(std::span<const std::array<Index, 3>> triangles);
  std::span<const Point2> points() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadify::detail
