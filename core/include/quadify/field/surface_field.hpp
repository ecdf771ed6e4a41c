// Direction fields on surface meshes, and the one field type every stage reads (planar or on a surface).
#pragma once

#include <variant>
#include <vector>

#include "quadify/field/direction_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/surface.hpp"

namespace quadify {

// A direction field on a surface mesh: 3D vectors at its vertices or at its triangles (need not be unit or
// tangent; zero: no preference), averaged as plain vectors or as 4-fold crosses; or, per vertex, the principal
// directions of a symmetric tensor field (an analysis result, attached.hpp).
struct SurfaceField {
  using At = ValuesAt;
  At at = At::kTriangle;
  Averaging averaging = Averaging::kCross;
  std::vector<Point3> values;
  // Empty, or (kVertex only) a symmetric tensor per vertex, `values` then holding its principal directions: the
  // field between vertices is the principal direction of the tensor interpolated there (exact for a linear tensor).
  std::vector<Eigen::Matrix3d> tensors;
};

// The unit tangent direction of `field` on triangle t of `mesh` (whose frame is `frame`) at its point with
// barycentric coordinates `barycentric`: the values projected onto t's plane, encoded in t's frame
// ((cos 4θ, sin 4θ) for crosses), interpolated barycentrically for kVertex, decoded; zero where there is none.
// With tensors: the barycentric mean of the corners' tensors, its principal_direction in t's plane (zero where that
// is isotropic to 1e-9 of the corners' mean tensor norm).
Point3 surface_direction(const SurfaceField& field, const TriMesh& mesh, size_t t, const TangentFrame& frame,
                         const std::array<double, 3>& barycentric);

// What the field stage yields: a planar field (a planar mesh and the planar sources) or a field on the surface.
using MeshField = std::variant<DirectionField, SurfaceField>;

// How the stages read a MeshField: by triangle and point. A view: the field and the mesh must outlive it. A field
// per triangle is decoded once here (on `threads` threads and vector lanes: the same bits), its direction on each
// triangle kept.
class FieldView {
 public:
  FieldView(const DirectionField& planar) : grid_(&planar), in_plane_(true) {}  // NOLINT: a grid is a view of itself
  // A planar mesh (is_planar) is read in the plane whatever the field: a grid, or values on its vertices or triangles.
  FieldView(const MeshField& field, const TriMesh& mesh, int threads = 1);

  // Whether the stages read the mesh in the plane (x, y): a planar field, or a surface field on a planar mesh.
  bool is_planar() const { return in_plane_; }
  bool is_grid() const { return grid_ != nullptr; }  // a planar field of its own, read at any (x, y)
  Averaging averaging() const { return grid_ != nullptr ? grid_->averaging() : surface_->averaging; }

  // Eq. 7's direction for a quad q in the plane (x, y) made of triangles t0 (q0's side of the diagonal q1–q3) and
  // t1 (kNone: a quad of t0 alone; both kNone: no source): a grid read at q's centroid, values read there on the
  // triangle the centroid lies in (zero without a source). is_planar() only.
  Point2 in_plane(const Quad& q, int32_t t0, int32_t t1) const;

  // The unit tangent direction on triangle t at p (a point of it, or near it: read at p's projection onto t's
  // plane, clamped to t); zero where the field has none. A grid is read at (x, y).
  Point3 direction(size_t t, const Point3& p) const;
  // The same carried onto the plane with unit normal `normal` (rotate_onto from t's normal): what eq. 7 reads for a
  // quad, the same whichever arm of a cross the field gives on t.
  Point3 direction_onto(size_t t, const Point3& p, const Point3& normal) const;

  // direction_onto in four steps, for many reads in turn: each step taken for all of them before the next, so that
  // their long chains of dependent divisions and square roots overlap (one read's chain leaves the CPU idle). The
  // same bits as direction_onto. begin_read: for values per vertex, t's frame (every other field: the direction
  // itself); blend: the values' blend at p in that frame, still encoded; decode: that blend decoded; direction_onto:
  // carried onto `normal`.
  struct Read {
    size_t t = 0;
    Point3 at = Point3::Zero();       // p
    Point2 encoded = Point2::Zero();  // values per vertex: the blend in `frame`, until decoded
    Point3 direction = Point3::Zero(), normal = Point3::UnitZ();  // on t, in t's plane (normal): once decoded
    TangentFrame frame;
    enum class Step : uint8_t { kDone, kBlend, kDecode } next = Step::kDone;
  };
  void begin_read(size_t t, const Point3& p, Read& read) const;
  // Whether begin_read leaves blend and decode anything to do (a field of values per vertex on a surface).
  bool reads_in_steps() const { return surface_ != nullptr && surface_->at == SurfaceField::At::kVertex; }
  void blend(Read& read) const;
  void decode(Read& read) const;
  Point3 direction_onto(const Read& read, const Point3& normal) const;

  // The field on a surface and its mesh (null for a grid): for a reader that takes many reads at once in its own
  // lanes (surface scoring's), with these steps' bits.
  const SurfaceField* surface() const { return surface_; }
  const TriMesh* mesh() const { return mesh_; }

 private:
  Point3 direction(size_t t, const Point3& p, const Point3* onto) const;

  // A field per triangle on triangle t: its direction (the same anywhere on t) and t's frame normal.
  struct OnTriangle {
    Point3 direction, normal;
  };

  const DirectionField* grid_ = nullptr;
  const SurfaceField* surface_ = nullptr;
  const TriMesh* mesh_ = nullptr;  // the surface field's
  bool in_plane_ = false;
  std::vector<OnTriangle> on_triangle_;  // a field per triangle, computed once
  // Values per vertex (no tensors) on a planar mesh: each encoded in the plane's frame once, which is the frame of
  // every triangle facing up (blend reads them there; the same bits as encoding them at each read).
  std::vector<Point2> encoded_in_plane_;
};

// The one of a quad's two source triangles (t0 holds q0's side of the diagonal q1–q3; t1 kNone: t0 alone) that
// the point p of its plane lies in, its corners `q` in that plane.
int32_t source_triangle_at(const Quad& q, const Point2& p, int32_t t0, int32_t t1);

}  // namespace quadify
