// Direction fields on surface meshes, and the one field type every stage reads (planar or on a surface).
#pragma once

#include <variant>
#include <vector>

#include "quadify/field/direction_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/surface.hpp"

namespace quadify {

// A direction field on a surface mesh: 3D vectors at its vertices or at its triangles (need not be unit or
// tangent; zero: no preference), averaged as plain vectors or as 4-fold crosses.
struct SurfaceField {
  enum class At { kVertex, kTriangle };
  At at = At::kTriangle;
  Averaging averaging = Averaging::kCross;
  std::vector<Point3> values;
};

// The unit tangent direction of `field` on triangle t of `mesh` (whose frame is `frame`) at its point with
// barycentric coordinates `barycentric`: the values projected onto t's plane, encoded in t's frame
// ((cos 4θ, sin 4θ) for crosses), interpolated barycentrically for kVertex, decoded; zero where there is none.
Point3 surface_direction(const SurfaceField& field, const TriMesh& mesh, size_t t, const TangentFrame& frame,
                         const std::array<double, 3>& barycentric);

// What the field stage yields: a planar field (a planar mesh and the planar sources) or a field on the surface.
using MeshField = std::variant<DirectionField, SurfaceField>;

// How the stages read a MeshField: by triangle and point. A view: the field and the mesh must outlive it. A field
// per triangle on a surface is decoded once here (on `threads` threads), its direction on each triangle kept.
class FieldView {
 public:
  FieldView(const DirectionField& planar) : planar_(&planar) {}  // NOLINT: a planar field is a view of itself
  FieldView(const MeshField& field, const TriMesh& mesh, int threads = 1);

  bool is_planar() const { return planar_ != nullptr; }
  const DirectionField& planar() const { return *planar_; }  // is_planar() only
  Averaging averaging() const { return is_planar() ? planar_->averaging() : surface_->averaging; }

  // The unit tangent direction on triangle t at p (a point of it, or near it: read at p's projection onto t's
  // plane, clamped to t); zero where the field has none. A planar field is read at (x, y).
  Point3 direction(size_t t, const Point3& p) const;

 private:
  const DirectionField* planar_ = nullptr;
  const SurfaceField* surface_ = nullptr;
  const TriMesh* mesh_ = nullptr;           // the surface's
  std::vector<Point3> triangle_direction_;  // a field per triangle: its direction on each (the same anywhere on it)
};

}  // namespace quadify
