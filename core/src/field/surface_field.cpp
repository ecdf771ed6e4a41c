#include "quadify/field/surface_field.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "../parallel.hpp"
#include "lanes.hpp"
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

namespace {

// ---------------------------------------------------------------------------------------------------------------
// A field per triangle read once per triangle (FieldView), kLanes triangles at a time on vector lanes (lanes.hpp):
// triangle_frame (frame_of_plane of polygon_normal<3>, e1 along the first side), encoded_in with kCross off the
// plane (the unit tangent's cross by one quotient) and decoded_in, each lane the scalar code's operations in its
// order. A lane where the scalar code would take another branch (corners at one z, where it may take the plane's own
// frame; a corner or side not finite; a degenerate triangle; a first side along the normal; a tangent part too short
// or a fourth power not normal) says so, and the scalar code decides it.

using namespace field_lanes;

struct LaneTriangles {
  LaneValues ax, ay, az, bx, by, bz, cx, cy, cz, vx, vy, vz;  // corners a, b, c and the field's value v
};
// Per lane: the direction on the triangle, its frame normal, and ok: 0 where the scalar code decides.
struct LaneDirections {
  LaneValues dx, dy, dz, nx, ny, nz, ok;
};

template <size_t W>
[[gnu::always_inline]] inline void triangle_directions_lanes(const LaneTriangles& t, LaneDirections& out) {
  using V = typename Wide<W>::V;
  const V zero = {}, one = zero + 1, largest = zero + std::numeric_limits<double>::max();
  const V smallest = zero + std::numeric_limits<double>::min();
  auto store = [](LaneValues& lanes, size_t first, const V& v) { std::memcpy(&lanes[first], &v, sizeof(V)); };
  for (size_t first = 0; first < kLanes; first += W) {
    V ax, ay, az, bx, by, bz, cx, cy, cz, vx, vy, vz;
    for (auto [to, from] : {std::pair{&ax, &t.ax},
                            {&ay, &t.ay},
                            {&az, &t.az},
                            {&bx, &t.bx},
                            {&by, &t.by},
                            {&bz, &t.bz},
                            {&cx, &t.cx},
                            {&cy, &t.cy},
                            {&cz, &t.cz},
                            {&vx, &t.vx},
                            {&vy, &t.vy},
                            {&vz, &t.vz}})
      std::memcpy(to, &(*from)[first], sizeof(V));
    V other = zero;  // > 0 where the scalar code decides: each condition adds to it
    // polygon_normal<3>: (0 + u × w) / |·| with u = b − a, w = c − a.
    const V ux = bx - ax, uy = by - ay, uz = bz - az, wx = cx - ax, wy = cy - ay, wz = cz - az;
    const V all = ax + ay + az + ux + uy + uz + wx + wy + wz;  // not finite where any of them is not (or overflows)
    other += all - all == zero ? zero : one;
    const V dz_b = bz - az, dz_c = cz - az;
    const V at_one_z = (dz_b < zero ? -dz_b : dz_b) + (dz_c < zero ? -dz_c : dz_c);
    other += at_one_z == zero ? one : zero;
    const V px = zero + (uy * wz - uz * wy), py = zero + (uz * wx - ux * wz), pz = zero + (ux * wy - uy * wx);
    V length = px * px + py * py + pz * pz;
    lane_sqrt<W>(length);
    other += length > zero ? zero : one;
    other += length <= largest ? zero : one;
    const V nx = px / length, ny = py / length, nz = pz / length;
    // frame_of_plane(a, n, u): e1 = u − (u·n) n, normalised; e2 = n × e1.
    const V d = ux * nx + uy * ny + uz * nz;
    V e1x = ux - d * nx, e1y = uy - d * ny, e1z = uz - d * nz;
    V e1_length = e1x * e1x + e1y * e1y + e1z * e1z;
    other += e1_length > 1e-24 * (ux * ux + uy * uy + uz * uz) ? zero : one;
    lane_sqrt<W>(e1_length);
    e1x = e1x / e1_length, e1y = e1y / e1_length, e1z = e1z / e1_length;
    const V e2x = ny * e1z - nz * e1y, e2y = nz * e1x - nx * e1z, e2z = nx * e1y - ny * e1x;
    // encoded_in, kCross off the plane: the tangent part (a, b), its cross (p² − q², 2pq) / |(a, b)|⁴.
    const V a = vx * e1x + vy * e1y + vz * e1z, b = vx * e2x + vy * e2y + vz * e2z;
    const V l2 = a * a + b * b, l4 = l2 * l2;
    other += l4 >= smallest ? zero : one;
    other += l4 <= largest ? zero : one;
    other += l2 > 1e-24 * (vx * vx + vy * vy + vz * vz) ? zero : one;
    const V p = a * a - b * b, q = 2 * a * b;
    const V ex = (p * p - q * q) / l4, ey = 2 * p * q / l4;
    // decoded_in: decode_direction_fast, zero where |e| is not above 1e-9, else in space.
    V e_length, dx, dy;
    decode_cross_lanes<W>(ex, ey, e_length, dx, dy);
    other += ex * ex + ey * ey <= largest ? zero : one;
    const auto decoded = e_length > zero + 1e-9;
    store(out.dx, first, decoded ? dx * e1x + dy * e2x : zero);
    store(out.dy, first, decoded ? dx * e1y + dy * e2y : zero);
    store(out.dz, first, decoded ? dx * e1z + dy * e2z : zero);
    store(out.nx, first, nx), store(out.ny, first, ny), store(out.nz, first, nz);
    store(out.ok, first, other > zero ? zero : one);
  }
}

void triangle_directions_baseline(const LaneTriangles& t, LaneDirections& out) { triangle_directions_lanes<4>(t, out); }
#if defined(__x86_64__)
[[gnu::target("avx512f")]] void triangle_directions_avx512(const LaneTriangles& t, LaneDirections& out) {
  triangle_directions_lanes<8>(t, out);
}
[[gnu::target("avx2")]] void triangle_directions_avx2(const LaneTriangles& t, LaneDirections& out) {
  triangle_directions_lanes<4>(t, out);
}
#endif

void triangle_directions(const LaneTriangles& t, LaneDirections& out) {
#if defined(__x86_64__)
  if (lane_width() == 8) return triangle_directions_avx512(t, out);
  if (lane_width() == 4) return triangle_directions_avx2(t, out);
#endif
  triangle_directions_baseline(t, out);
}

}  // namespace

FieldView::FieldView(const MeshField& field, const TriMesh& mesh, int threads)
    : grid_(std::get_if<DirectionField>(&field)), surface_(std::get_if<SurfaceField>(&field)), mesh_(&mesh) {
  in_plane_ = grid_ != nullptr || quadify::is_planar(mesh.vertices);
  if (surface_ == nullptr) return;
  if (surface_->at == SurfaceField::At::kVertex) {
    if (!in_plane_ || !surface_->tensors.empty()) return;
    encoded_in_plane_.resize(surface_->values.size());
    const TangentFrame plane;  // the xy frame: triangle_frame's for a triangle of the plane facing up
    detail::for_each_block(encoded_in_plane_.size(), threads, [&](size_t, size_t begin, size_t end) {
      for (size_t v = begin; v < end; ++v)
        encoded_in_plane_[v] = encoded_in(plane, surface_->values[v], surface_->averaging);
    });
    return;
  }
  on_triangle_.resize(mesh.triangles.size());
  // A field per triangle does not read the barycentric coordinates: its direction and t's frame normal, once.
  auto scalar = [&](size_t t) {
    const auto& tri = mesh.triangles[t];
    const TangentFrame frame = triangle_frame(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    on_triangle_[t] = {surface_direction(*surface_, mesh, t, frame, {}), frame.n};
  };
  const bool on_lanes = surface_->averaging == Averaging::kCross && surface_->tensors.empty();
  detail::for_each_block(mesh.triangles.size(), threads, [&](size_t, size_t begin, size_t end) {
    if (!on_lanes) {
      for (size_t t = begin; t < end; ++t) scalar(t);
      return;
    }
    for (size_t first = begin; first < end; first += kLanes) {
      const size_t lanes = std::min(kLanes, end - first);
      LaneTriangles in;
      for (size_t j = 0; j < kLanes; ++j) {  // the spare lanes repeat the last triangle
        const size_t t = first + std::min(j, lanes - 1);
        const auto& tri = mesh.triangles[t];
        const Point3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
        const Point3& v = surface_->values[t];
        in.ax[j] = a.x(), in.ay[j] = a.y(), in.az[j] = a.z(), in.bx[j] = b.x(), in.by[j] = b.y(), in.bz[j] = b.z();
        in.cx[j] = c.x(), in.cy[j] = c.y(), in.cz[j] = c.z(), in.vx[j] = v.x(), in.vy[j] = v.y(), in.vz[j] = v.z();
      }
      LaneDirections out;
      triangle_directions(in, out);
      for (size_t j = 0; j < lanes; ++j) {
        if (out.ok[j] == 0) {
          scalar(first + j);
          continue;
        }
        on_triangle_[first + j] = {{out.dx[j], out.dy[j], out.dz[j]}, {out.nx[j], out.ny[j], out.nz[j]}};
      }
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
  if (frame.is_xy && !encoded_in_plane_.empty()) {  // blend_at_vertices' sum, each value encoded once
    Point2 value = Point2::Zero();
    for (int k = 0; k < 3; ++k) value += l[k] * encoded_in_plane_[tri[k]];
    read.encoded = value;
  } else {
    read.encoded = blend_at_vertices(*surface_, *mesh_, read.t, frame, l);
  }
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
