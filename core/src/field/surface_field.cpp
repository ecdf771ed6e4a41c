#include "quadify/field/surface_field.hpp"

#include <algorithm>

#include "../parallel.hpp"

namespace quadify {
namespace {

// A value as t's frame encodes it: its tangent part, unit, encoded; zero for a value with no tangent part.
Point2 encoded_in(const TangentFrame& frame, const Point3& value, Averaging averaging) {
  const Point2 tangent = frame.tangent(value);
  const double length = length_fast(tangent);
  if (!(length > 1e-12 * value.norm()) || !std::isfinite(length)) return Point2::Zero();
  return encode_direction(tangent / length, averaging);
}

// The triangle's frame: the plane its field is read in.
TangentFrame frame_of(const TriMesh& mesh, size_t t) {
  const auto& tri = mesh.triangles[t];
  return triangle_frame(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
}

}  // namespace

Point3 surface_direction(const SurfaceField& field, const TriMesh& mesh, size_t t, const TangentFrame& frame,
                         const std::array<double, 3>& barycentric) {
  Point2 value = Point2::Zero();
  if (field.at == SurfaceField::At::kTriangle) {
    value = encoded_in(frame, field.values[t], field.averaging);
  } else {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) value += barycentric[k] * encoded_in(frame, field.values[tri[k]], field.averaging);
  }
  const Point2 d = decode_direction_fast(value, field.averaging);
  return d.squaredNorm() > 0 ? frame.to_space(d) : Point3::Zero();
}

FieldView::FieldView(const MeshField& field, const TriMesh& mesh, int threads)
    : planar_(std::get_if<DirectionField>(&field)), surface_(std::get_if<SurfaceField>(&field)), mesh_(&mesh) {
  if (is_planar() || surface_->at != SurfaceField::At::kTriangle) return;
  triangle_direction_.resize(mesh.triangles.size());
  detail::for_each_block(mesh.triangles.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t)  // a field per triangle does not read the barycentric coordinates
      triangle_direction_[t] = surface_direction(*surface_, mesh, t, frame_of(mesh, t), {});
  });
}

Point3 FieldView::direction(size_t t, const Point3& p) const {
  if (is_planar()) {
    const Point2 d = planar().direction_at(xy(p));
    return {d.x(), d.y(), 0};
  }
  if (surface_->at == SurfaceField::At::kTriangle) return triangle_direction_[t];
  const auto& tri = mesh_->triangles[t];
  const TangentFrame frame = frame_of(*mesh_, t);
  const Point2 pa = frame.to_plane(mesh_->vertices[tri[0]]), pb = frame.to_plane(mesh_->vertices[tri[1]]),
               pc = frame.to_plane(mesh_->vertices[tri[2]]);
  const double twice_area = cross(pb - pa, pc - pa);
  std::array<double, 3> l = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  if (twice_area != 0) {
    l = barycentric(frame.to_plane(p), pa, pb, pc, twice_area);
    double sum = 0;
    for (double& x : l) sum += (x = std::max(x, 0.0));  // clamped to the triangle
    for (double& x : l) x = sum > 0 ? x / sum : 1.0 / 3;
  }
  return surface_direction(*surface_, *mesh_, t, frame, l);
}

}  // namespace quadify
