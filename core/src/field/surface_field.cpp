#include "quadify/field/surface_field.hpp"

#include <algorithm>

#include "../parallel.hpp"
#include "quadify/field/attached.hpp"

namespace quadify {
namespace {

// A value as t's frame encodes it: its tangent part, unit, encoded; zero for a value with no tangent part.
Point2 encoded_in(const TangentFrame& frame, const Point3& value, Averaging averaging) {
  const Point2 tangent = frame.tangent(value);
  if (averaging == Averaging::kCross && !frame.is_xy) {
    // Off the plane: the unit tangent's cross by one quotient and no square root (the plane keeps its bits, below).
    const double l2 = tangent.squaredNorm(), l4 = l2 * l2;
    if (std::isnormal(l4) && l2 > 1e-24 * value.squaredNorm()) return cross_times_length4(tangent) / l4;
  }
  const double length = length_fast(tangent);
  if (!(length > 1e-12 * value.norm()) || !std::isfinite(length)) return Point2::Zero();
  return encode_direction(tangent / length, averaging);
}

}  // namespace

namespace {

// The encoded value of a field per vertex (no tensors) on triangle t at barycentric coordinates `barycentric`, in t's
// frame; and that value decoded, in space: surface_direction's two halves.
Point2 blend_at_vertices(const SurfaceField& field, const TriMesh& mesh, size_t t, const TangentFrame& frame,
                         const std::array<double, 3>& barycentric) {
  const auto& tri = mesh.triangles[t];
  Point2 value = Point2::Zero();
  for (int k = 0; k < 3; ++k) value += barycentric[k] * encoded_in(frame, field.values[tri[k]], field.averaging);
  return value;
}

Point3 decoded_in(const TangentFrame& frame, const Point2& value, Averaging averaging) {
  const Point2 d = decode_direction_fast(value, averaging);
  return d.squaredNorm() > 0 ? frame.to_space(d) : Point3::Zero();
}

}  // namespace

Point3 surface_direction(const SurfaceField& field, const TriMesh& mesh, size_t t, const TangentFrame& frame,
                         const std::array<double, 3>& barycentric) {
  if (!field.tensors.empty()) {  // per vertex (FieldView checks)
    const auto& tri = mesh.triangles[t];
    Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
    double size = 0;
    for (int k = 0; k < 3; ++k) {
      T += barycentric[k] * field.tensors[tri[k]];
      size += barycentric[k] * field.tensors[tri[k]].norm();
    }
    return principal_direction(T, frame, size);
  }
  const Point2 value = field.at == SurfaceField::At::kTriangle ? encoded_in(frame, field.values[t], field.averaging)
                                                               : blend_at_vertices(field, mesh, t, frame, barycentric);
  return decoded_in(frame, value, field.averaging);
}

FieldView::FieldView(const MeshField& field, const TriMesh& mesh, int threads)
    : grid_(std::get_if<DirectionField>(&field)), surface_(std::get_if<SurfaceField>(&field)), mesh_(&mesh) {
  in_plane_ = grid_ != nullptr || quadify::is_planar(mesh.vertices);
  if (surface_ == nullptr || surface_->at != SurfaceField::At::kTriangle) return;
  on_triangle_.resize(mesh.triangles.size());
  detail::for_each_block(mesh.triangles.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {  // a field per triangle does not read the barycentric coordinates
      const auto& tri = mesh.triangles[t];
      const TangentFrame frame = triangle_frame(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
      on_triangle_[t] = {surface_direction(*surface_, mesh, t, frame, {}), frame.n};
    }
  });
}

int32_t source_triangle_at(const Quad& q, const Point2& p, int32_t t0, int32_t t1) {
  if (t1 == kNone) return t0;
  const Point2 diagonal = q[3] - q[1];
  return (cross(diagonal, p - q[1]) > 0) == (cross(diagonal, q[0] - q[1]) > 0) ? t0 : t1;
}

Point2 FieldView::in_plane(const Quad& q, int32_t t0, int32_t t1) const {
  const Point2 centroid = quad_centroid(q);
  if (grid_ != nullptr) return grid_->direction_at(centroid);
  if (t0 == kNone || !centroid.allFinite()) return Point2::Zero();
  const int32_t t = source_triangle_at(q, centroid, t0, t1);
  return xy(direction(static_cast<size_t>(t), Point3(centroid.x(), centroid.y(), mesh_->vertices[0].z())));
}

Point3 FieldView::direction(size_t t, const Point3& p) const { return direction(t, p, nullptr); }
Point3 FieldView::direction_onto(size_t t, const Point3& p, const Point3& normal) const {
  return direction(t, p, &normal);
}

Point3 FieldView::direction(size_t t, const Point3& p, const Point3* onto) const {
  Read read;
  begin_read(t, p, read);
  blend(read);
  decode(read);
  return onto != nullptr ? direction_onto(read, *onto) : read.direction;
}

void FieldView::begin_read(size_t t, const Point3& p, Read& read) const {
  read.next = Read::Step::kDone;
  if (grid_ != nullptr) {
    const Point2 d = grid_->direction_at(xy(p));
    read.direction = {d.x(), d.y(), 0};
    read.normal = Point3::UnitZ();  // a planar mesh's: a grid's direction is not carried onto another plane
    return;
  }
  if (surface_->at == SurfaceField::At::kTriangle) {
    const OnTriangle& on = on_triangle_[t];
    read.direction = on.direction;
    read.normal = on.normal;
    return;
  }
  const auto& tri = mesh_->triangles[t];
  read.t = t;
  read.at = p;
  read.frame = triangle_frame(mesh_->vertices[tri[0]], mesh_->vertices[tri[1]], mesh_->vertices[tri[2]]);
  read.normal = read.frame.n;
  read.next = Read::Step::kBlend;
}

void FieldView::blend(Read& read) const {
  if (read.next != Read::Step::kBlend) return;
  const TangentFrame& frame = read.frame;
  const auto& tri = mesh_->triangles[read.t];
  const Point3 &a = mesh_->vertices[tri[0]], &b = mesh_->vertices[tri[1]], &c = mesh_->vertices[tri[2]];
  const Point2 pa = frame.to_plane(a), pb = frame.to_plane(b), pc = frame.to_plane(c);
  const double twice_area = cross(pb - pa, pc - pa);
  std::array<double, 3> l = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  if (twice_area != 0) {
    l = barycentric(frame.to_plane(read.at), pa, pb, pc, twice_area);
    double sum = 0;
    for (double& x : l) sum += (x = std::max(x, 0.0));  // clamped to the triangle
    for (double& x : l) x = sum > 0 ? x / sum : 1.0 / 3;
  }
  if (!surface_->tensors.empty()) {
    read.direction = surface_direction(*surface_, *mesh_, read.t, frame, l);
    read.next = Read::Step::kDone;
    return;
  }
  read.encoded = blend_at_vertices(*surface_, *mesh_, read.t, frame, l);
  read.next = Read::Step::kDecode;
}

void FieldView::decode(Read& read) const {
  if (read.next != Read::Step::kDecode) return;
  read.direction = decoded_in(read.frame, read.encoded, surface_->averaging);
  read.next = Read::Step::kDone;
}

Point3 FieldView::direction_onto(const Read& read, const Point3& normal) const {
  if (grid_ != nullptr) return read.direction;  // read in the plane
  return rotate_onto(read.direction, read.normal, normal);
}

}  // namespace quadify
