#include "quadify/field/surface_field.hpp"

#include <algorithm>

#include "../parallel.hpp"

namespace quadify {
namespace {

// A value as t's frame encodes it: its tangent part, unit, encoded; zero for a value with no tangent part.
Point2 encoded_in(const TangentFrame& frame, const Point3& value, Averaging averaging) {
  const Point2 tangent = frame.tangent(value);
  const double length = std::hypot(tangent.x(), tangent.y());
  if (!(length > 1e-12 * value.norm()) || !std::isfinite(length)) return Point2::Zero();
  return encode_direction(tangent / length, averaging);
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
  const Point2 d = decode_direction(value, field.averaging);
  return d.squaredNorm() > 0 ? frame.to_space(d) : Point3::Zero();
}

FieldView::FieldView(const MeshField& field, const TriMesh& mesh, int threads)
    : planar_(std::get_if<DirectionField>(&field)), surface_(std::get_if<SurfaceField>(&field)), mesh_(&mesh) {
  if (is_planar()) return;
  const size_t n = mesh.triangles.size();
  const bool per_triangle = surface_->at == SurfaceField::At::kTriangle;
  if (per_triangle) {
    triangle_direction_.resize(n);
  } else {
    triangles_.resize(n);
  }
  detail::for_each_block(n, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      const auto& tri = mesh.triangles[t];
      const Point3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      const TangentFrame frame = triangle_frame(a, b, c);
      if (per_triangle) {  // the barycentric coordinates are not read
        triangle_direction_[t] = surface_direction(*surface_, mesh, t, frame, {});
        continue;
      }
      const Point2 pa = frame.to_plane(a), pb = frame.to_plane(b), pc = frame.to_plane(c);
      triangles_[t] = {frame, {pa, pb, pc}, cross(pb - pa, pc - pa)};
    }
  });
}

Point3 FieldView::direction(size_t t, const Point3& p) const {
  if (is_planar()) {
    const Point2 d = planar().direction_at(xy(p));
    return {d.x(), d.y(), 0};
  }
  if (surface_->at == SurfaceField::At::kTriangle) return triangle_direction_[t];
  const TriangleInFrame& seen = triangles_[t];
  const auto& [pa, pb, pc] = seen.corners;
  std::array<double, 3> l = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  if (seen.twice_area != 0) {
    l = barycentric(seen.frame.to_plane(p), pa, pb, pc, seen.twice_area);
    double sum = 0;
    for (double& x : l) sum += (x = std::max(x, 0.0));  // clamped to the triangle
    for (double& x : l) x = sum > 0 ? x / sum : 1.0 / 3;
  }
  return surface_direction(*surface_, *mesh_, t, seen.frame, l);
}

}  // namespace quadify
