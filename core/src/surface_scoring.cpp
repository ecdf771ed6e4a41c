#include "surface_scoring.hpp"

#include <array>
#include <cfloat>
#include <cstring>

// Every function with vector arguments is internal and inlined: no ABI to keep.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace quadify::detail {
namespace {

// ---------------------------------------------------------------------------------------------------------------
// Lanes: W doubles side by side (GCC's vector extensions), each lane the arithmetic of one read in the order the
// scalar steps take it (Eigen's dot products and squared norms sum x, y, z left to right; its cross is the textbook
// formula; this file is compiled without fused multiply-adds), so that a lane's bits are that read's.

template <size_t W>
struct Lanes {
  typedef double V __attribute__((vector_size(8 * W)));
  typedef int64_t M __attribute__((vector_size(8 * W)));  // a comparison's lanes: −1 true, 0 false
};

// A root on every lane: vectorised (vsqrtpd) in the functions below compiled for AVX-512 and AVX2, since this file does
// not ask sqrt to set errno.
template <typename V>
[[gnu::always_inline]] inline V lane_sqrt(V v) {
  for (size_t i = 0; i < sizeof(V) / sizeof(double); ++i) v[i] = __builtin_sqrt(v[i]);
  return v;
}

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
  Array tx, ty;  // out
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
    const V along_n = dot(ab, n);
    const Vec3<V> e = {ab.x - along_n * n.x, ab.y - along_n * n.y, ab.z - along_n * n.z};
    const V e_length2 = dot(e, e);
    ok &= e_length2 > (zero + 1e-24) * dot(ab, ab);
    const V e_length = lane_sqrt(e_length2);
    const Vec3<V> e1 = {e.x / e_length, e.y / e_length, e.z / e_length};
    const Vec3<V> e2 = cross(n, e1);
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
    // decode_direction_fast: |value| (length_fast's root), then two half angles (half_angle), each bisector's length
    // by its root.
    const V value2 = value_x * value_x + value_y * value_y;
    ok &= is_normal_square<V, M>(value2);
    const V value_length = lane_sqrt(value2);
    ok &= value_length > zero + 1e-9;
    V hx = value_x, hy = value_y, h_length = value_length;
    for (int half = 0; half < 2; ++half) {
      const V bx = one + hx / h_length, by = hy / h_length;
      const V b2 = bx * bx + by * by;
      ok &= is_normal_square<V, M>(b2);
      const V b_length = lane_sqrt(b2);
      ok &= b_length > zero + 1e-12;
      hx = bx / b_length, hy = by / b_length;
      if (half == 0) {
        const V h2 = hx * hx + hy * hy;
        ok &= is_normal_square<V, M>(h2);
        h_length = lane_sqrt(h2);
      }
    }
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
    store<W>(r.tx, first, has_length ? tu / length : zero), store<W>(r.ty, first, has_length ? tv / length : zero);
  }
}

template <size_t W>
[[gnu::always_inline]] inline void read_lanes(ReadLanes& r, size_t count, bool vertex_values) {
  if (vertex_values) decode_vertex_values<W>(r, count);
  tangents_onto_quads<W>(r, count);
}

void read_lanes_baseline(ReadLanes& r, size_t count, bool vertex_values) { read_lanes<2>(r, count, vertex_values); }
#if defined(__x86_64__)
[[gnu::target("avx512f")]] void read_lanes_avx512(ReadLanes& r, size_t count, bool vertex_values) {
  read_lanes<8>(r, count, vertex_values);
}
[[gnu::target("avx2")]] void read_lanes_avx2(ReadLanes& r, size_t count, bool vertex_values) {
  read_lanes<4>(r, count, vertex_values);
}
#endif

// The widest lanes the CPU runs, or `width` (a test's choice among them).
void read_lanes_dispatch(ReadLanes& r, size_t count, bool vertex_values, int width) {
#if defined(__x86_64__)
  static const int widest = __builtin_cpu_supports("avx512f") ? 8 : __builtin_cpu_supports("avx2") ? 4 : 2;
  if (width == 0 || width > widest) width = widest;
  if (width == 8) return read_lanes_avx512(r, count, vertex_values);
  if (width == 4) return read_lanes_avx2(r, count, vertex_values);
#endif
  read_lanes_baseline(r, count, vertex_values);
}

void set3(ReadLanes::Array& x, ReadLanes::Array& y, ReadLanes::Array& z, size_t i, const Point3& p) {
  x[i] = p.x(), y[i] = p.y(), z[i] = p.z();
}

}  // namespace

bool read_tangents(const FieldView& field, const FieldPoint* point, const TangentFrame* const* frame, size_t count,
                   Point2* tangent, int width, size_t* in_steps) {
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
    set3(r.qnx, r.qny, r.qnz, lane, frame[i]->n);
    set3(r.q1x, r.q1y, r.q1z, lane, frame[i]->e1);
    set3(r.q2x, r.q2y, r.q2z, lane, frame[i]->e2);
    r.quad_is_xy[lane] = frame[i]->is_xy ? -1 : 0;
  };
  for (size_t i = 0; i < count; ++i) fill(i, i);
  for (size_t lane = count; lane % 8 != 0; ++lane) fill(lane, count - 1);  // the last group's spare lanes
  read_lanes_dispatch(r, count, vertex_values, width);
  for (size_t i = 0; i < count; ++i) {
    if (vertex_values && r.fallback[i]) {  // the read one step at a time
      if (in_steps) ++*in_steps;
      FieldView::Read read;
      field.begin_read(point[i].triangle, point[i].at, read);
      field.blend(read);
      field.decode(read);
      tangent[i] = directionality_tangent(*frame[i], field, read);
    } else {
      tangent[i] = {r.tx[i], r.ty[i]};
    }
  }
  return true;
}

void score_surface_quads(std::span<SurfaceCandidate> quads, const FieldView& field, double weight,
                         double cos_max_warp) {
  for (SurfaceCandidate& c : quads) {
    c.splits = quad_splits(c.quad.corners);                  // the warp test's normals; the first make the quad's
    c.is_candidate = !warp_exceeds(c.splits, cos_max_warp);  // the other diagonal's split folds more than a feature
  }
  for (SurfaceCandidate& c : quads)
    if (c.is_candidate) c.quad = surface_quad(c.quad.corners, c.splits);
  for (SurfaceCandidate& c : quads) {
    if (!c.is_candidate) continue;
    c.e_g = geometric_irregularity(c.quad.in_plane);
    c.is_candidate = !(c.e_g >= 1.0 && !is_strictly_convex(c.quad.in_plane));
  }
  if (!(weight > 0)) return;  // e_d 0
  std::array<SurfaceCandidate*, kMaxSurfaceQuads> scored = {};
  std::array<FieldPoint, kMaxSurfaceQuads> point = {};
  std::array<const TangentFrame*, kMaxSurfaceQuads> frame = {};
  size_t n = 0;
  for (SurfaceCandidate& c : quads) {
    if (!c.is_candidate) continue;
    point[n] = directionality_point(c.quad, c.t0, c.t1);
    frame[n] = &c.quad.frame;
    scored[n++] = &c;
  }
  std::array<Point2, kMaxSurfaceQuads> tangent;
  if (read_tangents(field, point.data(), frame.data(), n, tangent.data())) {
    for (size_t i = 0; i < n; ++i) scored[i]->e_d = directionality_error(scored[i]->quad.in_plane, tangent[i]);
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
