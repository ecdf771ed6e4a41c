#include "surface_scoring.hpp"

#include <array>
#include <cfloat>
#include <cstring>
#include <limits>

#include "field/lanes.hpp"
#include "quad_lanes.hpp"

namespace quadify::detail {
namespace {

using namespace quad_lanes;  // NOLINT(google-build-using-namespace): the lanes' own vocabulary

// ---------------------------------------------------------------------------------------------------------------
// Lanes: W doubles side by side (field/lanes.hpp's), each lane the arithmetic of one candidate in the order the scalar
// steps take it (Eigen's dot products and squared norms sum x, y, z left to right; its cross is the textbook formula;
// this file is compiled without fused multiply-adds), so that a lane's bits are that candidate's.

template <typename V>
struct Vec3 {
  V x, y, z;
};
template <typename V>
[[gnu::always_inline]] inline Vec3<V> operator-(const Vec3<V>& a, const Vec3<V>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <typename V>
[[gnu::always_inline]] inline V dot(const Vec3<V>& a, const Vec3<V>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <typename V>
[[gnu::always_inline]] inline Vec3<V> cross(const Vec3<V>& a, const Vec3<V>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <typename V, typename M>
[[gnu::always_inline]] inline M is_finite(const Vec3<V>& a) {  // x − x is 0 for finite x, NaN otherwise
  const V zero = {};
  return (a.x - a.x == zero) & (a.y - a.y == zero) & (a.z - a.z == zero);
}
template <typename V, typename M>
[[gnu::always_inline]] inline M is_normal_square(const V& s) {  // std::isnormal of a value ≥ 0 or NaN
  const V zero = {};
  return (s >= zero + DBL_MIN) & (s <= zero + DBL_MAX);
}

// frame_of_plane's tangents (surface.hpp) of the plane with unit normal n: e1 along `side` projected into the plane,
// where that is long enough (else `ok` is cleared), e2 = n × e1.
template <typename V, typename M>
[[gnu::always_inline]] inline void frame_in_plane(const Vec3<V>& n, const Vec3<V>& side, M& ok, Vec3<V>& e1,
                                                  Vec3<V>& e2) {
  const V zero = {};
  const V along_n = dot(side, n);
  const Vec3<V> e = {side.x - along_n * n.x, side.y - along_n * n.y, side.z - along_n * n.z};
  const V e_length2 = dot(e, e);
  ok &= e_length2 > (zero + 1e-24) * dot(side, side);
  const V e_length = lane_sqrt(e_length2);
  e1 = {e.x / e_length, e.y / e_length, e.z / e_length};
  e2 = cross(n, e1);
}

// The SoA copy of a chunk's reads, kMaxSurfaceQuads lanes.
struct ReadLanes {
  using Array = std::array<double, kMaxSurfaceQuads>;
  // Values per vertex: the source triangle's corners, their values and the point read (FieldView::begin_read, blend).
  Array ax, ay, az, bx, by, bz, cx, cy, cz, vax, vay, vaz, vbx, vby, vbz, vcx, vcy, vcz, px, py, pz;
  // The field's direction on the triangle and its normal (decoded: FieldView::Read's direction and normal).
  Array dx, dy, dz, nx, ny, nz;
  // The quad's frame: its normal, its tangents, and whether it is the plane z = const itself (is_xy).
  Array qnx, qny, qnz, q1x, q1y, q1z, q2x, q2y, q2z;
  std::array<int64_t, kMaxSurfaceQuads> quad_is_xy, fallback;
  Array u[4], v[4];   // the quad's corners in its frame
  Array tx, ty, e_d;  // out: eq. 7's unit direction in the quad's frame, and eq. 7
};

template <size_t W>
[[gnu::always_inline]] inline typename Lanes<W>::V load(const ReadLanes::Array& a, size_t first) {
  typename Lanes<W>::V v;
  std::memcpy(&v, &a[first], sizeof v);
  return v;
}
template <size_t W>
[[gnu::always_inline]] inline Vec3<typename Lanes<W>::V> load3(const ReadLanes::Array& x, const ReadLanes::Array& y,
                                                               const ReadLanes::Array& z, size_t first) {
  return {load<W>(x, first), load<W>(y, first), load<W>(z, first)};
}
template <size_t W>
[[gnu::always_inline]] inline void store(ReadLanes::Array& a, size_t first, const typename Lanes<W>::V& v) {
  std::memcpy(&a[first], &v, sizeof v);
}

// FieldView::begin_read, blend and decode of a kCross field per vertex (no tensors) on lanes: the source triangle's
// frame (triangle_frame: polygon_normal, frame_of_plane), the barycentric coordinates clamped to it, the corners'
// values encoded in it (encoded_in) and blended, decoded (decode_direction_fast: two half angles) and put in space.
// Lanes that leave that path (a triangle at one z, a branch other than the common one, hypot's range) are marked.
template <size_t W>
[[gnu::always_inline]] inline void decode_vertex_values(ReadLanes& r, size_t count) {
  using V = typename Lanes<W>::V;
  using M = typename Lanes<W>::M;
  const V zero = {}, one = zero + 1, third = zero + 1.0 / 3;
  for (size_t first = 0; first < count; first += W) {
    const Vec3<V> a = load3<W>(r.ax, r.ay, r.az, first), b = load3<W>(r.bx, r.by, r.bz, first),
                  c = load3<W>(r.cx, r.cy, r.cz, first), p = load3<W>(r.px, r.py, r.pz, first);
    // triangle_frame: polygon_normal of (a, b, c), its finiteness guard, its one term summed from +0, unit_or_zero.
    const Vec3<V> ab = b - a, ac = c - a;
    M ok = is_finite<V, M>(a) & is_finite<V, M>(ab) & is_finite<V, M>(ac);
    ok &= ~((b.z == a.z) & (c.z == a.z));  // at one z: maybe the plane's own frame (in_xy_plane_facing_up)
    const Vec3<V> raw = cross(ab, ac);
    const Vec3<V> sum = {zero + raw.x, zero + raw.y, zero + raw.z};
    const V length = lane_sqrt(dot(sum, sum));
    ok &= length > zero;
    const Vec3<V> n = {sum.x / length, sum.y / length, sum.z / length};
    // frame_of_plane(a, n, b − a): e1 along b − a in the plane, where that is long enough.
    Vec3<V> e1, e2;
    frame_in_plane<V, M>(n, ab, ok, e1, e2);
    // blend: the corners and p in the frame (to_plane: relative to its origin a), barycentric, clamped, normalised.
    const auto to_plane = [&](const Vec3<V>& x, V& u, V& v) {
      const Vec3<V> d = x - a;
      u = dot(d, e1), v = dot(d, e2);
    };
    V pau, pav, pbu, pbv, pcu, pcv, ppu, ppv;
    to_plane(a, pau, pav), to_plane(b, pbu, pbv), to_plane(c, pcu, pcv), to_plane(p, ppu, ppv);
    const V twice_area = (pbu - pau) * (pcv - pav) - (pbv - pav) * (pcu - pau);
    const V l1 = ((ppu - pau) * (pcv - pav) - (ppv - pav) * (pcu - pau)) / twice_area;
    const V l2 = ((pbu - pau) * (ppv - pav) - (pbv - pav) * (ppu - pau)) / twice_area;
    V l[3] = {one - l1 - l2, l1, l2};
    V l_sum = zero;
    for (V& x : l) l_sum = l_sum + (x = x < zero ? zero : x);  // std::max(x, 0.0)
    const M has_area = twice_area != zero;
    for (V& x : l) x = has_area ? (l_sum > zero ? x / l_sum : third) : third;
    // The corners' values encoded in the frame (cross_times_length4 over |tangent|⁴), blended from +0.
    V value_x = zero, value_y = zero;
    const std::array<Vec3<V>, 3> values = {load3<W>(r.vax, r.vay, r.vaz, first), load3<W>(r.vbx, r.vby, r.vbz, first),
                                           load3<W>(r.vcx, r.vcy, r.vcz, first)};
    for (int k = 0; k < 3; ++k) {
      const V tu = dot(values[k], e1), tv = dot(values[k], e2);
      const V t2 = tu * tu + tv * tv, t4 = t2 * t2;
      ok &= is_normal_square<V, M>(t4) & (t2 > (zero + 1e-24) * dot(values[k], values[k]));
      const V pu = tu * tu - tv * tv, pv = 2.0 * tu * tv;
      value_x = value_x + l[k] * ((pu * pu - pv * pv) / t4);
      value_y = value_y + l[k] * ((2.0 * pu * pv) / t4);
    }
    // decode_direction_fast: where |value|² is a normal double (length_fast's root) and |value| above 1e-9, its two
    // half angles.
    V value_length, hx, hy;
    field_lanes::decode_cross_lanes<W>(value_x, value_y, value_length, hx, hy);
    ok &= is_normal_square<V, M>(value_x * value_x + value_y * value_y) & (value_length > zero + 1e-9);
    ok &= hx * hx + hy * hy > zero;  // decoded_in: a nonzero direction is put in space
    store<W>(r.dx, first, hx * e1.x + hy * e2.x), store<W>(r.dy, first, hx * e1.y + hy * e2.y);
    store<W>(r.dz, first, hx * e1.z + hy * e2.z);
    store<W>(r.nx, first, n.x), store<W>(r.ny, first, n.y), store<W>(r.nz, first, n.z);
    const M fallback = ~ok;
    std::memcpy(&r.fallback[first], &fallback, sizeof fallback);
  }
}

// direction_onto (rotate_onto the quad's normal) and end_directionality's unit tangent in the quad's frame, on lanes.
template <size_t W>
[[gnu::always_inline]] inline void tangents_onto_quads(ReadLanes& r, size_t count) {
  using V = typename Lanes<W>::V;
  using M = typename Lanes<W>::M;
  const V zero = {}, one = zero + 1;
  for (size_t first = 0; first < count; first += W) {
    const Vec3<V> d = load3<W>(r.dx, r.dy, r.dz, first), from = load3<W>(r.nx, r.ny, r.nz, first),
                  to = load3<W>(r.qnx, r.qny, r.qnz, first);
    // rotate_onto(d, from, to): Rodrigues from ±from (the sign nearer to) onto to; d itself where they agree.
    const M flip = dot(from, to) < zero;
    const Vec3<V> a = {flip ? -from.x : from.x, flip ? -from.y : from.y, flip ? -from.z : from.z};
    const Vec3<V> w = cross(a, to);
    const M same = dot(w, w) == zero;
    const V s = one + dot(a, to);
    const Vec3<V> wd = cross(w, d), wwd = cross(w, wd);
    const Vec3<V> onto = {same ? d.x : (d.x + wd.x) + wwd.x / s, same ? d.y : (d.y + wd.y) + wwd.y / s,
                          same ? d.z : (d.z + wd.z) + wwd.z / s};
    // The quad frame's tangent (its x, y where it is the plane's own frame), unit or zero.
    M quad_is_xy;
    std::memcpy(&quad_is_xy, &r.quad_is_xy[first], sizeof quad_is_xy);
    const Vec3<V> e1 = load3<W>(r.q1x, r.q1y, r.q1z, first), e2 = load3<W>(r.q2x, r.q2y, r.q2z, first);
    const V tu = quad_is_xy ? onto.x : dot(onto, e1), tv = quad_is_xy ? onto.y : dot(onto, e2);
    const V length = lane_sqrt(tu * tu + tv * tv);
    const M has_length = length > zero;
    const V du = has_length ? tu / length : zero, dv = has_length ? tv / length : zero;
    store<W>(r.tx, first, du), store<W>(r.ty, first, dv);
    std::array<V, 4> u, v;
    for (int k = 0; k < 4; ++k) u[k] = load<W>(r.u[k], first), v[k] = load<W>(r.v[k], first);
    store<W>(r.e_d, first, directionality_error<V, M>(u, v, du, dv));
  }
}

struct ReadKernel {
  template <size_t W>
  [[gnu::always_inline]] static void run(ReadLanes* r, size_t count, bool vertex_values) {
    if (vertex_values) decode_vertex_values<W>(*r, count);
    tangents_onto_quads<W>(*r, count);
  }
};

// The quads of a chunk on lanes: their corners in, and their splits' warp test, their frame, their corners in it and
// eq. 6 of those out (quad_splits, warp_exceeds, surface_quad, geometric_irregularity).
struct QuadLanes {
  using Array = std::array<double, kMaxSurfaceQuads>;
  Array x[4], y[4], z[4];                                      // the corners
  Array ox, oy, oz, e1x, e1y, e1z, e2x, e2y, e2z, nx, ny, nz;  // the frame
  Array u[4], v[4];                                            // the corners in it
  Array e_g;
  Array px, py, pz;                             // where eq. 7 reads the field (directionality_point)
  std::array<int64_t, kMaxSurfaceQuads> at_t0;  // on t0 (else t1)
  std::array<int64_t, kMaxSurfaceQuads> exceeds, fallback;
};

// below_c_root (quality.cpp) on lanes, c the same on all: dot < c·√product as that rounds, decided by the squares
// where the product is far from under- and overflow and they differ by more than 1e-10 of it.
template <typename V, typename M>
[[gnu::always_inline]] inline M below_c_root(const V& dot, double c, const V& product) {
  const V zero = {};
  M below = dot < c * lane_sqrt(product);
  if (!(std::abs(c) >= 1e-10 && std::abs(c) <= 4)) return below;
  const M guard = (product >= zero + 1e-280) & (product <= zero + 1e280) & (dot - dot == zero);
  const V dot2 = dot * dot, bar2 = c * c * product;
  const M all = zero == zero, none = ~all;
  below = guard & (dot2 > bar2 * (1 + 1e-10)) ? (c < 0 ? all : none) : below;
  below = guard & (dot2 < bar2 * (1 - 1e-10)) ? (c > 0 ? all : none) : below;
  if (c < 0) below = guard & ~(dot < zero) ? none : below;
  if (c > 0) below = guard & ~(dot > zero) ? all : below;
  return below;
}

struct QuadKernel {
  template <size_t W>
  [[gnu::always_inline]] static void run(QuadLanes* lanes, size_t count, double cos_max_warp) {
    QuadLanes& r = *lanes;
    using V = typename Lanes<W>::V;
    using M = typename Lanes<W>::M;
    const V zero = {};
    for (size_t first = 0; first < count; first += W) {
      std::array<Vec3<V>, 4> q;
      for (int k = 0; k < 4; ++k) q[k] = load3<W>(r.x[k], r.y[k], r.z[k], first);
      // quad_splits and warp_exceeds: the splits along q0–q2 and q1–q3, their normals' cosine against the limit's.
      std::array<Vec3<V>, 2> u, v;
      M exceeds = zero != zero;
      for (int k = 0; k < 2; ++k) {
        const Vec3<V>&a = q[k], &b = q[k + 1], &c = q[k + 2], &d = q[(k + 3) % 4];
        u[k] = cross(b - a, c - a), v[k] = cross(c - a, d - a);
        const V product = dot(u[k], u[k]) * dot(v[k], v[k]);
        exceeds |= (product > zero) & below_c_root<V, M>(dot(u[k], v[k]), cos_max_warp, product);
      }
      // surface_quad: polygon_normal from the first split ((0 + u0) + v0, unit), its finiteness guard; the frame of
      // the best-fit plane at the corners' mean, e1 along q0→q1 (frame_of_plane); the corners in it.
      const Vec3<V> q01 = q[1] - q[0], q03 = q[3] - q[0];
      M ok = is_finite<V, M>(q[0]) & is_finite<V, M>(q01) & is_finite<V, M>(q03);
      ok &= ~((q[1].z == q[0].z) & (q[2].z == q[0].z) & (q[3].z == q[0].z));  // at one z: maybe the plane's own
      const Vec3<V> sum = {(zero + u[0].x) + v[0].x, (zero + u[0].y) + v[0].y, (zero + u[0].z) + v[0].z};
      const V length = lane_sqrt(dot(sum, sum));
      ok &= length > zero;
      const Vec3<V> n = {sum.x / length, sum.y / length, sum.z / length};
      const Vec3<V> origin = {(((q[0].x + q[1].x) + q[2].x) + q[3].x) / 4, (((q[0].y + q[1].y) + q[2].y) + q[3].y) / 4,
                              (((q[0].z + q[1].z) + q[2].z) + q[3].z) / 4};
      Vec3<V> e1, e2;
      frame_in_plane<V, M>(n, q01, ok, e1, e2);
      std::array<V, 4> in_u, in_v;
      for (int k = 0; k < 4; ++k) {
        const Vec3<V> d = q[k] - origin;
        in_u[k] = dot(d, e1), in_v[k] = dot(d, e2);
        store<W>(r.u[k], first, in_u[k]), store<W>(r.v[k], first, in_v[k]);
      }
      store<W>(r.e_g, first, geometric_irregularity<V, M>(in_u, in_v));
      // directionality_point: the quad's area centroid (quad_centroid, as two triangles from its corner 0), on the
      // side of the diagonal q1–q3 it lies (source_triangle_at), in space.
      V area2 = zero, cu = zero, cv = zero;
      for (int k = 1; k < 3; ++k) {
        const V au = in_u[k] - in_u[0], av = in_v[k] - in_v[0], bu = in_u[k + 1] - in_u[0], bv = in_v[k + 1] - in_v[0];
        const V w = au * bv - av * bu;
        area2 = area2 + w;
        cu = cu + w * (au + bu), cv = cv + w * (av + bv);
      }
      const M has_area = area2 != zero;
      const V centroid_u = has_area ? in_u[0] + cu / (3 * area2) : (((in_u[0] + in_u[1]) + in_u[2]) + in_u[3]) / 4;
      const V centroid_v = has_area ? in_v[0] + cv / (3 * area2) : (((in_v[0] + in_v[1]) + in_v[2]) + in_v[3]) / 4;
      const V diagonal_u = in_u[3] - in_u[1], diagonal_v = in_v[3] - in_v[1];
      const M centroid_side = diagonal_u * (centroid_v - in_v[1]) - diagonal_v * (centroid_u - in_u[1]) > zero;
      const M corner_0_side = diagonal_u * (in_v[0] - in_v[1]) - diagonal_v * (in_u[0] - in_u[1]) > zero;
      const M at_t0 = centroid_side == corner_0_side;
      std::memcpy(&r.at_t0[first], &at_t0, sizeof at_t0);
      store<W>(r.px, first, origin.x + (centroid_u * e1.x + centroid_v * e2.x));
      store<W>(r.py, first, origin.y + (centroid_u * e1.y + centroid_v * e2.y));
      store<W>(r.pz, first, origin.z + (centroid_u * e1.z + centroid_v * e2.z));
      store<W>(r.ox, first, origin.x), store<W>(r.oy, first, origin.y), store<W>(r.oz, first, origin.z);
      store<W>(r.e1x, first, e1.x), store<W>(r.e1y, first, e1.y), store<W>(r.e1z, first, e1.z);
      store<W>(r.e2x, first, e2.x), store<W>(r.e2y, first, e2.y), store<W>(r.e2z, first, e2.z);
      store<W>(r.nx, first, n.x), store<W>(r.ny, first, n.y), store<W>(r.nz, first, n.z);
      const M fallback = ~ok;
      std::memcpy(&r.exceeds[first], &exceeds, sizeof exceeds);
      std::memcpy(&r.fallback[first], &fallback, sizeof fallback);
    }
  }
};

void set3(ReadLanes::Array& x, ReadLanes::Array& y, ReadLanes::Array& z, size_t i, const Point3& p) {
  x[i] = p.x(), y[i] = p.y(), z[i] = p.z();
}

}  // namespace

bool read_directionality(const FieldView& field, const SurfaceQuad* const* quad, const FieldPoint* point, size_t count,
                         double* e_d, Point2* tangent, int width, size_t* in_steps) {
  const SurfaceField* surface = field.surface();
  if (surface == nullptr || count > kMaxSurfaceQuads) return false;
  const bool vertex_values = surface->at == SurfaceField::At::kVertex;
  if (vertex_values && (!surface->tensors.empty() || surface->averaging != Averaging::kCross)) return false;
  if (count == 0) return true;
  const TriMesh& mesh = *field.mesh();
  ReadLanes r;
  const auto fill = [&](size_t lane, size_t i) {  // lane from read i
    if (vertex_values) {
      const auto& tri = mesh.triangles[point[i].triangle];
      set3(r.ax, r.ay, r.az, lane, mesh.vertices[tri[0]]);
      set3(r.bx, r.by, r.bz, lane, mesh.vertices[tri[1]]);
      set3(r.cx, r.cy, r.cz, lane, mesh.vertices[tri[2]]);
      set3(r.vax, r.vay, r.vaz, lane, surface->values[tri[0]]);
      set3(r.vbx, r.vby, r.vbz, lane, surface->values[tri[1]]);
      set3(r.vcx, r.vcy, r.vcz, lane, surface->values[tri[2]]);
      set3(r.px, r.py, r.pz, lane, point[i].at);
    } else {  // a field per triangle: its direction there, decoded once (FieldView)
      FieldView::Read read;
      field.begin_read(point[i].triangle, point[i].at, read);
      set3(r.dx, r.dy, r.dz, lane, read.direction);
      set3(r.nx, r.ny, r.nz, lane, read.normal);
    }
    const TangentFrame& frame = quad[i]->frame;
    set3(r.qnx, r.qny, r.qnz, lane, frame.n);
    set3(r.q1x, r.q1y, r.q1z, lane, frame.e1);
    set3(r.q2x, r.q2y, r.q2z, lane, frame.e2);
    r.quad_is_xy[lane] = frame.is_xy ? -1 : 0;
    for (int k = 0; k < 4; ++k) r.u[k][lane] = quad[i]->in_plane[k].x(), r.v[k][lane] = quad[i]->in_plane[k].y();
  };
  for (size_t i = 0; i < count; ++i) fill(i, i);
  for (size_t lane = count; lane % 4 != 0; ++lane) fill(lane, count - 1);  // the last group's spare lanes
  in_lanes<ReadKernel>(width, &r, count, vertex_values);
  for (size_t i = 0; i < count; ++i) {
    if (vertex_values && r.fallback[i]) {  // the read one step at a time
      if (in_steps) ++*in_steps;
      FieldView::Read read;
      field.begin_read(point[i].triangle, point[i].at, read);
      field.blend(read);
      field.decode(read);
      const Point2 d = directionality_tangent(quad[i]->frame, field, read);
      e_d[i] = quadify::directionality_error(quad[i]->in_plane, d);
      if (tangent) tangent[i] = d;
    } else {
      e_d[i] = r.e_d[i];
      if (tangent) tangent[i] = {r.tx[i], r.ty[i]};
    }
  }
  return true;
}

void score_quads_in_lanes(std::span<SurfaceCandidate> quads, double cos_max_warp, int width) {
  QuadLanes r;
  const auto fill = [&](size_t lane, size_t i) {
    for (int k = 0; k < 4; ++k) {
      const Point3& p = quads[i].quad.corners[k];
      r.x[k][lane] = p.x(), r.y[k][lane] = p.y(), r.z[k][lane] = p.z();
    }
  };
  for (size_t i = 0; i < quads.size(); ++i) fill(i, i);
  for (size_t lane = quads.size(); lane % 4 != 0; ++lane) fill(lane, quads.size() - 1);
  in_lanes<QuadKernel>(width, &r, quads.size(), cos_max_warp);
  for (size_t i = 0; i < quads.size(); ++i) {
    SurfaceCandidate& c = quads[i];
    c.is_candidate = !r.exceeds[i];  // the other diagonal's split folds more than a feature
    if (!c.is_candidate) continue;
    if (r.fallback[i]) {
      c.quad = surface_quad(c.quad.corners);
      c.e_g = quadify::geometric_irregularity(c.quad.in_plane);
      c.point = directionality_point(c.quad, c.t0, c.t1);
      continue;
    }
    c.e_g = r.e_g[i];
    c.point = {static_cast<size_t>(r.at_t0[i] ? c.t0 : c.t1), {r.px[i], r.py[i], r.pz[i]}};
    TangentFrame& f = c.quad.frame;
    f.is_xy = false;
    f.origin = {r.ox[i], r.oy[i], r.oz[i]}, f.n = {r.nx[i], r.ny[i], r.nz[i]};
    f.e1 = {r.e1x[i], r.e1y[i], r.e1z[i]}, f.e2 = {r.e2x[i], r.e2y[i], r.e2z[i]};
    for (int k = 0; k < 4; ++k) c.quad.in_plane[k] = {r.u[k][i], r.v[k][i]};
  }
}

void score_surface_quads(std::span<SurfaceCandidate> quads, const FieldView& field, double weight,
                         double cos_max_warp) {
  score_quads_in_lanes(quads, cos_max_warp);
  for (SurfaceCandidate& c : quads) {
    if (!c.is_candidate) continue;
    c.is_candidate = !(c.e_g >= 1.0 && !is_strictly_convex(c.quad.in_plane));
  }
  if (!(weight > 0)) return;  // e_d 0
  std::array<SurfaceCandidate*, kMaxSurfaceQuads> scored = {};
  std::array<const SurfaceQuad*, kMaxSurfaceQuads> quad = {};
  std::array<FieldPoint, kMaxSurfaceQuads> point = {};
  size_t n = 0;
  for (SurfaceCandidate& c : quads) {
    if (!c.is_candidate) continue;
    quad[n] = &c.quad;
    point[n] = c.point;
    scored[n++] = &c;
  }
  std::array<double, kMaxSurfaceQuads> e_d;
  if (read_directionality(field, quad.data(), point.data(), n, e_d.data())) {
    for (size_t i = 0; i < n; ++i) scored[i]->e_d = e_d[i];
    return;
  }
  std::array<FieldView::Read, kMaxSurfaceQuads> read;  // FieldView's steps, each for all reads before the next
  for (size_t i = 0; i < n; ++i) field.begin_read(point[i].triangle, point[i].at, read[i]);
  if (field.reads_in_steps()) {
    for (size_t i = 0; i < n; ++i) field.blend(read[i]);
    for (size_t i = 0; i < n; ++i) field.decode(read[i]);
  }
  for (size_t i = 0; i < n; ++i) scored[i]->e_d = end_directionality(scored[i]->quad, field, read[i]);
}

}  // namespace quadify::detail
