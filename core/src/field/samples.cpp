#include "quadify/field/samples.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>

#include "grid_cell.hpp"
#include "lanes.hpp"
#include "parallel.hpp"
#include "quadify/surface.hpp"
#include "radix_sort.hpp"

namespace quadify {

DirectionField DirectionField::from_samples(const FieldSamples& samples, const GridSpec& spec, Averaging averaging,
                                            int max_per_cell, const RunControl& control, int threads) {
  // §4.4: limit the samples used per grid cell so that clusters do not outweigh the rest.
  std::vector<size_t> chosen;
  if (max_per_cell > 0) {
    const int cells_x = spec.nx - 1, cells_y = spec.ny - 1;
    std::vector<std::vector<size_t>> per_cell(static_cast<size_t>(cells_x) * cells_y);
    for (size_t k = 0; k < samples.points.size(); ++k) {
      const auto [i, s] = detail::grid_cell(samples.points[k].x(), spec.origin.x(), spec.spacing.x(), spec.nx);
      const auto [j, t] = detail::grid_cell(samples.points[k].y(), spec.origin.y(), spec.spacing.y(), spec.ny);
      per_cell[static_cast<size_t>(j) * cells_x + i].push_back(k);
    }
    for (const auto& cell : per_cell) {
      const size_t n = cell.size(), keep = std::min(n, static_cast<size_t>(max_per_cell));
      for (size_t m = 0; m < keep; ++m) chosen.push_back(cell[m * n / keep]);  // evenly spread over the cell's list
    }
    std::sort(chosen.begin(), chosen.end());
  } else {
    chosen.resize(samples.points.size());
    for (size_t k = 0; k < chosen.size(); ++k) chosen[k] = k;
  }
  // Structure of arrays, so that the inner loop of eq. 9 vectorises.
  const size_t ns = chosen.size();
  std::vector<double> px(ns), py(ns), ex(ns), ey(ns);
  for (size_t m = 0; m < ns; ++m) {
    const size_t k = chosen[m];
    const Point2 e = encode_direction(samples.directions[k].normalized(), averaging);
    px[m] = samples.points[k].x();
    py[m] = samples.points[k].y();
    ex[m] = e.x();
    ey[m] = e.y();
  }

  DirectionField field;
  field.spec_ = spec;
  field.averaging_ = averaging;
  const size_t nx = static_cast<size_t>(spec.nx), ny = static_cast<size_t>(spec.ny);
  field.values_.assign(nx * ny, Point2::Zero());
  field.weights_.assign(field.values_.size(), 0.0);
  // A sample closer than this to a grid point gives that point its own value (eq. 9's singularity).
  const double coincide2 = std::pow(1e-9 * std::min(spec.spacing.x(), spec.spacing.y()), 2);
  // Eq. 9's weights 1/r² in units of the grid's cell area, so that they neither underflow on a mesh of 1e90 nor
  // overflow on one of 1e-90 (the field does not change: eq. 9 divides by the sum of the weights).
  const double unit2 = spec.spacing.x() * spec.spacing.y();
  std::atomic<bool> stop{false};
  const detail::BlockControl block_control(control);
  detail::for_each_block(
      nx * ny, threads,
      [&](size_t row, size_t begin, size_t end) {
        if (stop.load(std::memory_order_relaxed)) return;
        if (!block_control.keep_going(Stage::kField, row, ny)) {
          stop = true;
          return;
        }
        for (size_t at = begin; at < end; ++at) {
          const double gx = spec.origin.x() + static_cast<double>(at % nx) * spec.spacing.x();
          const double gy = spec.origin.y() + static_cast<double>(at / nx) * spec.spacing.y();
          double wx = 0, wy = 0, weight_sum = 0, min_dist2 = std::numeric_limits<double>::infinity();
          for (size_t m = 0; m < ns; ++m) {  // eq. 9
            const double dx = gx - px[m], dy = gy - py[m];
            const double dist2 = dx * dx + dy * dy;
            min_dist2 = std::min(min_dist2, dist2);
            const double w = unit2 / dist2;
            wx += w * ex[m];
            wy += w * ey[m];
            weight_sum += w;
          }
          if (min_dist2 <= coincide2) {  // the samples on the point alone decide it
            wx = wy = weight_sum = 0;
            for (size_t m = 0; m < ns; ++m) {
              const double dx = gx - px[m], dy = gy - py[m];
              if (dx * dx + dy * dy > coincide2) continue;
              wx += ex[m];
              wy += ey[m];
              weight_sum += 1;
            }
          }
          field.values_[at] = Point2(wx, wy);
          field.weights_[at] = weight_sum;
        }
      },
      nx);
  return field;
}

void check_samples(const FieldSamples& samples, FaultList& faults) {
  if (samples.points.size() != samples.directions.size() ||
      (!samples.z.empty() && samples.z.size() != samples.points.size())) {
    faults.add(FaultKind::kBadOption, -1,
               "field.samples: " + std::to_string(samples.points.size()) + " points but " +
                   std::to_string(samples.directions.size()) + " directions" +
                   (samples.z.empty() ? "" : " and " + std::to_string(samples.z.size()) + " z values"));
    return;
  }
  if (samples.points.empty()) faults.add(FaultKind::kBadOption, -1, "field.samples: no samples given");
  for (size_t k = 0; k < samples.points.size(); ++k) {
    if (!samples.point3(k).allFinite()) {
      faults.add(FaultKind::kNonFiniteSamplePoint, static_cast<int64_t>(k),
                 "field.samples: point of sample " + std::to_string(k) + " is not finite");
    }
    const Point3 d = samples.direction3(k);
    if (!d.allFinite()) {
      faults.add(FaultKind::kNonFiniteFieldVector, static_cast<int64_t>(k),
                 "field.samples: direction of sample " + std::to_string(k) + " is not finite");
    } else if (!(d.squaredNorm() > 0)) {
      faults.add(FaultKind::kZeroFieldVector, static_cast<int64_t>(k),
                 "field.samples: direction of sample " + std::to_string(k) + " is zero");
    }
  }
}

namespace {

using namespace field_lanes;

// ---------------------------------------------------------------------------------------------------------------
// Eq. 9's inner loop: kLanes points of a surface against every sample, on the widest vector registers the CPU has
// (lanes.hpp: written once, compiled for each width, every operation IEEE-rounded lane by lane in the samples'
// order), so that each point's sums are the same bits on every CPU and lane width.

// The samples as the loop reads them (structure of arrays: unit directions) and eq. 9's constants.
struct SampleArrays {
  const double *px, *py, *pz, *dx, *dy, *dz;
  size_t count;
  double inverse_unit2, unit2, coincide2;
};
// The points (g) and their tangent frames (e1, e2), one lane each.
struct LanePoints {
  LaneValues gx, gy, gz, e1x, e1y, e1z, e2x, e2y, e2z;
};
// Lanes first, …, first + W − 1 of a group's points and their tangent frames (LanePoints, LaneVertices).
template <size_t W, typename Points, typename V = typename Wide<W>::V>
[[gnu::always_inline]] inline void load_point_frames(const Points& g, size_t first, V& gx, V& gy, V& gz, V& e1x, V& e1y,
                                                     V& e1z, V& e2x, V& e2y, V& e2z) {
  const auto load = [first](const LaneValues& from, V& to) { std::memcpy(&to, &from[first], sizeof(V)); };
  load(g.gx, gx), load(g.gy, gy), load(g.gz, gz);
  load(g.e1x, e1x), load(g.e1y, e1y), load(g.e1z, e1z);
  load(g.e2x, e2x), load(g.e2y, e2y), load(g.e2z, e2z);
}
// Per lane: Σ w·encoded, Σ w, and the nearest sample's squared distance.
struct LaneSums {
  LaneValues x, y, z, weight, min_dist2;
};

// Eq. 9's sums at each lane's point (in its frame); with `coincident_only`, the samples on it alone, each of weight
// 1. Weights 1/r² in units of the mean edge length squared (unit2), so that no mesh scale under- or overflows them.
// W lanes at a time.
template <Averaging averaging, size_t W>
[[gnu::always_inline]] inline void eq9_sums(const SampleArrays& s, const LanePoints& g, bool coincident_only,
                                            LaneSums& out) {
  using V = typename Wide<W>::V;
  const V zero = {}, one = zero + 1;
  for (size_t first = 0; first < kLanes; first += W) {
    V gx, gy, gz, e1x, e1y, e1z, e2x, e2y, e2z;  // lanes first, …, first + W − 1
    load_point_frames<W>(g, first, gx, gy, gz, e1x, e1y, e1z, e2x, e2y, e2z);
    V x = zero, y = zero, z = zero, weight = zero, min_dist2 = zero + std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < s.count; ++k) {
      const V rx = gx - s.px[k], ry = gy - s.py[k], rz = gz - s.pz[k];
      const V dist2 = rx * rx + ry * ry + rz * rz;
      min_dist2 = dist2 < min_dist2 ? dist2 : min_dist2;  // std::min's choice
      if constexpr (averaging == Averaging::kPaper) {
        const V w = coincident_only ? (dist2 <= s.coincide2 ? one : zero) : s.unit2 / dist2;
        x += w * s.dx[k], y += w * s.dy[k], z += w * s.dz[k];
        weight += w;
      } else {
        // The direction's tangent part (a, b) of squared length r2 has the cross (p² − q², 2pq) / r2² with
        // (p, q) = (a² − b², 2ab) (cross_times_length4 on lanes): its weight 1/r² and the division by r2² in one
        // quotient.
        const V a = s.dx[k] * e1x + s.dy[k] * e1y + s.dz[k] * e1z;
        const V b = s.dx[k] * e2x + s.dy[k] * e2y + s.dz[k] * e2z;
        const V r2 = a * a + b * b, r4 = r2 * r2;
        const V p = a * a - b * b, q = 2 * a * b;
        const V w_over_r4 =
            coincident_only ? (dist2 <= s.coincide2 ? one : zero) / r4 : 1.0 / (dist2 * s.inverse_unit2 * r4);
        // A direction perpendicular to the tangent plane has no say in it (adding +0 leaves a sum as it is).
        const auto tangent = r2 > 1e-24;
        x += tangent ? w_over_r4 * (p * p - q * q) : zero;
        y += tangent ? w_over_r4 * (2 * p * q) : zero;
        weight += tangent ? w_over_r4 * r4 : zero;
      }
    }
    std::memcpy(&out.x[first], &x, sizeof(V)), std::memcpy(&out.y[first], &y, sizeof(V));
    std::memcpy(&out.z[first], &z, sizeof(V)), std::memcpy(&out.weight[first], &weight, sizeof(V));
    std::memcpy(&out.min_dist2[first], &min_dist2, sizeof(V));
  }
}

template <Averaging averaging>
void eq9_sums_baseline(const SampleArrays& s, const LanePoints& g, bool coincident_only, LaneSums& out) {
  eq9_sums<averaging, 4>(s, g, coincident_only, out);
}
#if defined(__x86_64__)
template <Averaging averaging>
[[gnu::target("avx512f")]] void eq9_sums_avx512(const SampleArrays& s, const LanePoints& g, bool coincident_only,
                                                LaneSums& out) {
  eq9_sums<averaging, 8>(s, g, coincident_only, out);
}
template <Averaging averaging>
[[gnu::target("avx2")]] void eq9_sums_avx2(const SampleArrays& s, const LanePoints& g, bool coincident_only,
                                           LaneSums& out) {
  eq9_sums<averaging, 4>(s, g, coincident_only, out);
}
#endif

// The widest of the three the CPU runs (another architecture: the baseline's code, as its compiler vectorises it).
template <Averaging averaging>
void eq9_sums_dispatch(const SampleArrays& s, const LanePoints& g, bool coincident_only, LaneSums& out) {
#if defined(__x86_64__)
  if (lane_width() == 8) return eq9_sums_avx512<averaging>(s, g, coincident_only, out);
  if (lane_width() == 4) return eq9_sums_avx2<averaging>(s, g, coincident_only, out);
#endif
  eq9_sums_baseline<averaging>(s, g, coincident_only, out);
}

// ---------------------------------------------------------------------------------------------------------------
// The cube blend (samples_at_vertices on large meshes): kLanes vertices of one cube at a time against the cubes
// around it, on vector lanes, written once (blend_lanes) and compiled as eq9_sums is. Each lane takes the scalar
// formula's operations in its order (tangent_frame, the tent weights, the cross's quotient, length_fast and
// decode_direction_fast with kCross), IEEE-rounded one by one (-ffp-contract=off; sqrt is the instruction, exact):
// a cube with no say adds +0, which leaves a sum begun at +0 as it is (no partial sum is −0). Where the scalar
// formula would take another branch (a normal along its frame's axis, hypot for a square that overflows) the lane
// says so, and the caller takes the scalar functions there.

// The cubes as the blend reads them: representative vertex r, eq. 9's value there and its length (squared).
struct CubeArrays {
  const double *rx, *ry, *rz, *vx, *vy, *vz, *length, *length2;
  double inverse_cell;
};
// The lanes' vertices (g) and unit normals (n); their tangent frames (e1, e2) once blend_lanes has them.
struct LaneVertices {
  LaneValues gx, gy, gz, nx, ny, nz, e1x, e1y, e1z, e2x, e2y, e2z;
};
// Per lane: the value; kCross: the blend's mean in the frame (mx, my); frame_ok, decode_ok: 1, or 0 where the lane's
// frame or its decode needs the scalar functions.
struct LaneBlend {
  LaneValues x, y, z, mx, my, frame_ok, decode_ok;
};

// tangent_frame of the lanes' normals (frame_of_plane with `along` the x or y axis: its dot products as Eigen sums
// them, ((a·b)x + (a·b)y) + (a·b)z). Stops where a lane's e1 is too short (frame_of_plane's other branch).
template <size_t W>
[[gnu::always_inline]] inline void frames_lanes(LaneVertices& g, LaneBlend& out) {
  using V = typename Wide<W>::V;
  const V zero = {}, one = zero + 1;
  for (size_t first = 0; first < kLanes; first += W) {
    V nx, ny, nz;
    std::memcpy(&nx, &g.nx[first], sizeof(V)), std::memcpy(&ny, &g.ny[first], sizeof(V));
    std::memcpy(&nz, &g.nz[first], sizeof(V));
    const V ax = nx < zero ? -nx : nx, ay = ny < zero ? -ny : ny, az = nz < zero ? -nz : nz;  // std::abs
    // n nearest x (|n.x| above |n.y| and |n.z|): e1 along y. (One comparison a select: GCC 12 takes two combined, or
    // nested, lane by lane on AVX-512.)
    const V other = ax > ay ? az : ax;
    const V alx = ax > other ? zero : one, aly = one - alx, alz = zero;
    const V d = alx * nx + aly * ny + alz * nz;
    V e1x = alx - d * nx, e1y = aly - d * ny, e1z = alz - d * nz;
    V length2 = e1x * e1x + e1y * e1y + e1z * e1z;
    const auto long_enough = length2 > zero + 1e-24 * (alx * alx + aly * aly + alz * alz);
    lane_sqrt<W>(length2);
    e1x = e1x / length2, e1y = e1y / length2, e1z = e1z / length2;
    const V e2x = ny * e1z - nz * e1y, e2y = nz * e1x - nx * e1z, e2z = nx * e1y - ny * e1x;
    std::memcpy(&g.e1x[first], &e1x, sizeof(V)), std::memcpy(&g.e1y[first], &e1y, sizeof(V));
    std::memcpy(&g.e1z[first], &e1z, sizeof(V));
    std::memcpy(&g.e2x[first], &e2x, sizeof(V)), std::memcpy(&g.e2y[first], &e2y, sizeof(V));
    std::memcpy(&g.e2z[first], &e2z, sizeof(V));
    const V frame_ok = long_enough ? one : zero;
    std::memcpy(&out.frame_ok[first], &frame_ok, sizeof(V));
  }
}

// The blend at the lanes' vertices from the cubes `around` (in their order), frames given.
template <Averaging averaging, size_t W>
[[gnu::always_inline]] inline void blend_lanes(const CubeArrays& c, const int64_t* around, size_t count,
                                               const LaneVertices& g, LaneBlend& out) {
  using V = typename Wide<W>::V;
  const V zero = {}, one = zero + 1;
  for (size_t first = 0; first < kLanes; first += W) {
    V gx, gy, gz, e1x, e1y, e1z, e2x, e2y, e2z;
    load_point_frames<W>(g, first, gx, gy, gz, e1x, e1y, e1z, e2x, e2y, e2z);
    V sx = zero, sy = zero, sz = zero, weight = zero;
    for (size_t k = 0; k < count; ++k) {
      const int64_t i = around[k];
      // Tent weights Π max(0, 1 − |r − g|/side) ((x·y)·z), std::max(0.0, ·)'s choice: +0 for NaN and for −0.
      V ox = c.rx[i] - gx, oy = c.ry[i] - gy, oz = c.rz[i] - gz;
      ox = (ox < zero ? -ox : ox) * c.inverse_cell, oy = (oy < zero ? -oy : oy) * c.inverse_cell;
      oz = (oz < zero ? -oz : oz) * c.inverse_cell;
      const V tx = one - ox, ty = one - oy, tz = one - oz;
      const V w = (zero < tx ? tx : zero) * (zero < ty ? ty : zero) * (zero < tz ? tz : zero);
      weight += w;  // w is +0 where it has no say
      if constexpr (averaging == Averaging::kPaper) {
        const auto say = w > zero;
        sx += say ? w * c.vx[i] : zero, sy += say ? w * c.vy[i] : zero, sz += say ? w * c.vz[i] : zero;
      } else {
        const V a = c.vx[i] * e1x + c.vy[i] * e1y + c.vz[i] * e1z;
        const V b = c.vx[i] * e2x + c.vy[i] * e2y + c.vz[i] * e2z;
        const V l2 = a * a + b * b;
        const V l2_where_w = w > zero ? l2 : zero;  // w > 0 and l2 > 1e-24·|value|² (the bound is not negative)
        const auto say = l2_where_w > zero + 1e-24 * c.length2[i];
        const V scale = w * c.length[i] / (l2 * l2);
        const V p = a * a - b * b, q = 2 * a * b;
        sx += say ? scale * (p * p - q * q) : zero, sy += say ? scale * (2 * p * q) : zero;
      }
    }
    const auto some = weight > zero;
    V x, y, z;
    if constexpr (averaging == Averaging::kPaper) {
      x = some ? sx / weight : zero, y = some ? sy / weight : zero, z = some ? sz / weight : zero;
      std::memcpy(&out.mx[first], &zero, sizeof(V)), std::memcpy(&out.my[first], &zero, sizeof(V));
      std::memcpy(&out.decode_ok[first], &one, sizeof(V));
    } else {
      // length · to_space(decode_direction_fast(mean)).
      const V mx = sx / weight, my = sy / weight;
      V length, dx, dy;
      decode_cross_lanes<W>(mx, my, length, dx, dy);
      const V square = mx * mx + my * my, square_where_some = some ? square : zero;
      const V length_where_some = some ? length : zero;
      const auto decoded = length_where_some > zero + 1e-9;
      x = decoded ? length * (dx * e1x + dy * e2x) : zero, y = decoded ? length * (dx * e1y + dy * e2y) : zero;
      z = decoded ? length * (dx * e1z + dy * e2z) : zero;
      std::memcpy(&out.mx[first], &mx, sizeof(V)), std::memcpy(&out.my[first], &my, sizeof(V));
      const V decode_ok = square_where_some <= zero + std::numeric_limits<double>::max() ? one : zero;
      std::memcpy(&out.decode_ok[first], &decode_ok, sizeof(V));
    }
    std::memcpy(&out.x[first], &x, sizeof(V)), std::memcpy(&out.y[first], &y, sizeof(V));
    std::memcpy(&out.z[first], &z, sizeof(V));
  }
}

void frames_baseline(LaneVertices& g, LaneBlend& out) { frames_lanes<4>(g, out); }
template <Averaging averaging>
void blend_baseline(const CubeArrays& c, const int64_t* around, size_t count, const LaneVertices& g, LaneBlend& out) {
  blend_lanes<averaging, 4>(c, around, count, g, out);
}
#if defined(__x86_64__)
[[gnu::target("avx512f")]] void frames_avx512(LaneVertices& g, LaneBlend& out) { frames_lanes<8>(g, out); }
template <Averaging averaging>
[[gnu::target("avx512f")]] void blend_avx512(const CubeArrays& c, const int64_t* around, size_t count,
                                             const LaneVertices& g, LaneBlend& out) {
  blend_lanes<averaging, 8>(c, around, count, g, out);
}
[[gnu::target("avx2")]] void frames_avx2(LaneVertices& g, LaneBlend& out) { frames_lanes<4>(g, out); }
template <Averaging averaging>
[[gnu::target("avx2")]] void blend_avx2(const CubeArrays& c, const int64_t* around, size_t count, const LaneVertices& g,
                                        LaneBlend& out) {
  blend_lanes<averaging, 4>(c, around, count, g, out);
}
#endif

// frames_lanes and blend_lanes on the widest vector registers the CPU has.
void frames_dispatch(LaneVertices& g, LaneBlend& out) {
#if defined(__x86_64__)
  if (lane_width() == 8) return frames_avx512(g, out);
  if (lane_width() == 4) return frames_avx2(g, out);
#endif
  frames_baseline(g, out);
}
template <Averaging averaging>
void blend_dispatch(const CubeArrays& c, const int64_t* around, size_t count, const LaneVertices& g, LaneBlend& out) {
#if defined(__x86_64__)
  if (lane_width() == 8) return blend_avx512<averaging>(c, around, count, g, out);
  if (lane_width() == 4) return blend_avx2<averaging>(c, around, count, g, out);
#endif
  blend_baseline<averaging>(c, around, count, g, out);
}

// Eq. 9 at points of a surface, each with its unit normal (kCross encodes in its tangent plane).
class SurfaceEq9 {
 public:
  // Points evaluated together, kLanes at a time: each point's sums are those it would get alone, bit for bit.
  SurfaceEq9(const std::vector<Point3>& points, const std::vector<Point3>& directions, Averaging averaging,
             double mean_edge)
      : averaging_(averaging),
        unit2_(mean_edge > 0 ? mean_edge * mean_edge : 1.0),
        coincide2_(std::pow(1e-9 * mean_edge, 2)) {
    const size_t ns = points.size();
    for (auto* a : {&px_, &py_, &pz_, &dx_, &dy_, &dz_}) a->resize(ns);
    for (size_t k = 0; k < ns; ++k) {
      const Point3 d = directions[k].normalized();
      px_[k] = points[k].x(), py_[k] = points[k].y(), pz_[k] = points[k].z();
      dx_[k] = d.x(), dy_[k] = d.y(), dz_[k] = d.z();
    }
  }

  // The averaged direction at each point g[i] (unit normal normal[i]) scaled by |Σ w·encoded| / Σ w, into out[i]
  // for i < n; zero where nothing is left of it.
  void at_many(const Point3* g, const Point3* normal, size_t n, Point3* out) const {
    for (size_t first = 0; first < n; first += kLanes) {
      const size_t lanes = std::min(kLanes, n - first);
      LanePoints points;
      std::array<TangentFrame, kLanes> frames;
      for (size_t j = 0; j < kLanes; ++j) {  // the spare lanes repeat the last point
        const size_t i = first + std::min(j, lanes - 1);
        frames[j] = normal[i].squaredNorm() == 0 ? TangentFrame{} : tangent_frame(normal[i]);
        set_lane(points, j, g[i], frames[j]);
      }
      LaneSums all;
      sums(points, false, all);
      for (size_t j = 0; j < lanes; ++j) {
        const size_t i = first + j;
        if (normal[i].squaredNorm() == 0 || px_.empty()) {
          out[i] = Point3::Zero();
          continue;
        }
        std::array<double, 4> sum = {all.x[j], all.y[j], all.z[j], all.weight[j]};
        if (all.min_dist2[j] <= coincide2_) {  // eq. 9's singularity: the samples on the point decide
          LanePoints alone;
          for (size_t l = 0; l < kLanes; ++l) set_lane(alone, l, g[i], frames[j]);
          LaneSums coincident;
          sums(alone, true, coincident);
          sum = {coincident.x[0], coincident.y[0], coincident.z[0], coincident.weight[0]};
        }
        out[i] = direction(sum, frames[j]);
      }
    }
  }

 private:
  static void set_lane(LanePoints& lanes, size_t j, const Point3& g, const TangentFrame& frame) {
    lanes.gx[j] = g.x(), lanes.gy[j] = g.y(), lanes.gz[j] = g.z();
    lanes.e1x[j] = frame.e1.x(), lanes.e1y[j] = frame.e1.y(), lanes.e1z[j] = frame.e1.z();
    lanes.e2x[j] = frame.e2.x(), lanes.e2y[j] = frame.e2.y(), lanes.e2z[j] = frame.e2.z();
  }

  void sums(const LanePoints& points, bool coincident_only, LaneSums& out) const {
    const SampleArrays samples{px_.data(), py_.data(), pz_.data(), dx_.data(), dy_.data(),
                               dz_.data(), px_.size(), 1 / unit2_, unit2_,     coincide2_};
    if (averaging_ == Averaging::kPaper)
      eq9_sums_dispatch<Averaging::kPaper>(samples, points, coincident_only, out);
    else
      eq9_sums_dispatch<Averaging::kCross>(samples, points, coincident_only, out);
  }

  Point3 direction(const std::array<double, 4>& sum, const TangentFrame& frame) const {
    const double weight_sum = sum[3];
    if (!(weight_sum > 0)) return Point3::Zero();
    if (averaging_ == Averaging::kPaper) {
      const Point3 v(sum[0], sum[1], sum[2]);
      return v.norm() > 1e-9 * weight_sum ? Point3(v / weight_sum) : Point3(Point3::Zero());
    }
    const Point2 v(sum[0], sum[1]);
    return (std::hypot(v.x(), v.y()) / weight_sum) * frame.to_space(decode_direction(v, weight_sum, Averaging::kCross));
  }

  Averaging averaging_;
  double unit2_, coincide2_;
  std::vector<double> px_, py_, pz_, dx_, dy_, dz_;  // structure of arrays for the inner loop
};

// Vertices bucketed into cubes of side `cell` from `origin` (the box's low corner), cubes sorted by (x, y, z), each
// with its vertices; the occupied cubes of each column (x, y) found by a table, so that a cube is looked up by a short
// scan (a surface crosses a column in a few cubes). The box spans at most 128 cubes along each axis (the caller's
// side: at least its longest extent / 127), so the table has at most 128² columns.
struct CubeCells {
  using Coordinates = std::array<int64_t, 3>;
  std::vector<uint64_t> keys;          // sorted, one per occupied cube
  std::vector<uint32_t> start;         // keys.size() + 1 offsets into `vertices`
  std::vector<uint32_t> vertices;      // grouped by cube
  std::vector<uint32_t> column_start;  // size[0]·size[1] + 1 offsets into `keys`: column (x, y)'s cubes, by z
  Coordinates size = {1, 1, 1};        // cubes along each axis
  Point3 origin = Point3::Zero();
  double cell = 1;

  Coordinates coordinates(const Point3& p) const {
    Coordinates c;
    for (int a = 0; a < 3; ++a) c[a] = static_cast<int64_t>(std::floor((p[a] - origin[a]) / cell));
    return c;
  }
  // In (x, y, z) order: mixed radix.
  uint64_t key(const Coordinates& c) const {
    return (static_cast<uint64_t>(c[0]) * size[1] + static_cast<uint64_t>(c[1])) * size[2] +
           static_cast<uint64_t>(c[2]);
  }
  Coordinates coordinates_of(uint64_t key) const {
    const uint64_t column = key / size[2];
    return {static_cast<int64_t>(column / size[1]), static_cast<int64_t>(column % size[1]),
            static_cast<int64_t>(key % size[2])};
  }
  int64_t find(const Coordinates& c) const {
    for (int a = 0; a < 3; ++a)
      if (c[a] < 0 || c[a] >= size[a]) return -1;
    const uint64_t k = key(c);
    const size_t column = static_cast<size_t>(c[0] * size[1] + c[1]);
    for (uint32_t i = column_start[column]; i < column_start[column + 1] && keys[i] <= k; ++i)
      if (keys[i] == k) return i;
    return -1;
  }
};

CubeCells cube_cells(const std::vector<Point3>& vertices, const std::vector<uint8_t>& used, double cell,
                     const BoundingBox<Point3>& box, int threads) {
  CubeCells cells;
  cells.origin = box.lo;
  cells.cell = cell;
  const CubeCells::Coordinates last = cells.coordinates(box.hi);  // every used vertex's, axis by axis, at most these
  for (int a = 0; a < 3; ++a) cells.size[a] = last[a] + 1;
  // (key, vertex) of the used vertices in vertex order: counted, then written, in blocks on the threads.
  const size_t nv = vertices.size();
  std::vector<uint32_t> block_first(detail::block_count(nv) + 1, 0);
  detail::for_each_block(nv, threads, [&](size_t block, size_t begin, size_t end) {
    block_first[block + 1] = static_cast<uint32_t>(std::count(used.begin() + begin, used.begin() + end, 1));
  });
  for (size_t b = 1; b < block_first.size(); ++b) block_first[b] += block_first[b - 1];
  std::vector<std::pair<uint64_t, uint32_t>> keyed(block_first.back());
  detail::for_each_block(nv, threads, [&](size_t block, size_t begin, size_t end) {
    size_t k = block_first[block];
    for (size_t v = begin; v < end; ++v)
      if (used[v]) keyed[k++] = {cells.key(cells.coordinates(vertices[v])), static_cast<uint32_t>(v)};
  });
  // By cube, each cube's vertices in increasing order: keyed is built in vertex order, so the stable sort by cube
  // alone gives the order of sorting the pairs (on the threads).
  const uint64_t cubes = static_cast<uint64_t>(cells.size[0] * cells.size[1] * cells.size[2]);
  detail::stable_radix_sort(
      keyed, [](const std::pair<uint64_t, uint32_t>& k) { return k.first; }, std::bit_width(cubes), threads);
  for (size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      cells.keys.push_back(keyed[k].first);
      cells.start.push_back(static_cast<uint32_t>(k));
    }
    cells.vertices.push_back(keyed[k].second);
  }
  cells.start.push_back(static_cast<uint32_t>(keyed.size()));
  const size_t columns = static_cast<size_t>(cells.size[0] * cells.size[1]);
  cells.column_start.assign(columns + 1, 0);
  for (const uint64_t key : cells.keys) ++cells.column_start[key / cells.size[2] + 1];
  for (size_t c = 0; c < columns; ++c) cells.column_start[c + 1] += cells.column_start[c];
  return cells;
}

}  // namespace

Status samples_at_vertices(const TriMesh& mesh, const std::vector<Point3>& points,
                           const std::vector<Point3>& directions, Averaging averaging, std::vector<Point3>& values,
                           const RunControl& control, int threads, size_t exact_vertex_limit) {
  const std::vector<Point3>& vertices = mesh.vertices;
  const std::vector<std::array<Index, 3>>& triangles = mesh.triangles;
  const size_t nv = vertices.size();
  values.assign(nv, Point3::Zero());
  // Two tasks, side by side on two threads: the mean edge's sum (the sides' lengths, summed in the triangles' order:
  // a chain of dependent additions), and the vertex normals with the used vertices and their box.
  std::vector<Point3> normals;
  std::vector<uint8_t> used(nv, 0);
  double edge_sum = 0;
  BoundingBox<Point3> box;
  detail::for_each_block(
      2, threads,
      [&](size_t task, size_t, size_t) {
        if (task == 0) {
          for (const auto& tri : triangles)
            for (int k = 0; k < 3; ++k) edge_sum += (vertices[tri[(k + 1) % 3]] - vertices[tri[k]]).norm();
          return;
        }
        normals = vertex_normals(mesh);
        for (const auto& tri : triangles)
          for (const Index v : tri) used[v] = 1;
        for (size_t v = 0; v < nv; ++v)
          if (used[v]) box.add(vertices[v]);
      },
      1);
  const double mean_edge = triangles.empty() ? 1.0 : edge_sum / (3.0 * static_cast<double>(triangles.size()));
  const SurfaceEq9 eq9(points, directions, averaging, mean_edge);
  const size_t used_count = static_cast<size_t>(std::count(used.begin(), used.end(), 1));

  // Eq. 9 at `at[i]` with normal `normal_of[i]` for every i, in blocks over the threads.
  auto evaluate = [&](size_t n, auto&& point_of, auto&& normal_of, std::vector<Point3>& out) {
    out.assign(n, Point3::Zero());
    std::atomic<bool> stop{false};
    const detail::BlockControl block_control(control);
    constexpr size_t kBlockPoints = 256;
    const size_t blocks = detail::block_count(n, kBlockPoints);
    detail::for_each_block(
        n, threads,
        [&](size_t block, size_t begin, size_t end) {
          if (stop.load(std::memory_order_relaxed)) return;
          if (!block_control.keep_going(Stage::kField, block, blocks)) {
            stop = true;
            return;
          }
          std::array<Point3, kBlockPoints> points, point_normals;
          for (size_t i = begin; i < end; ++i) points[i - begin] = point_of(i), point_normals[i - begin] = normal_of(i);
          eq9.at_many(points.data(), point_normals.data(), end - begin, out.data() + begin);
        },
        kBlockPoints);
    return !stop.load();
  };
  auto cancelled = [] { return Status::cancelled("cancelled while averaging the field samples"); };

  if (used_count <= exact_vertex_limit) {
    if (!evaluate(
            nv, [&](size_t v) { return vertices[v]; }, [&](size_t v) { return used[v] ? normals[v] : Point3::Zero(); },
            values))
      return cancelled();
    return Status::ok();
  }

  // Large meshes: eq. 9 at one vertex per cube (about as many cubes as a planar grid has points: sides of two
  // mean edge lengths, at most 128 along the box's longest axis), the vertex nearest the mean of the cube's
  // vertices; every vertex then blends the cubes around it with tent weights Π (1 − |Δ|/side) per axis, each
  // cube's vector projected onto the vertex's tangent plane and encoded there (kCross).
  const double longest = box.size().maxCoeff();
  const double cell = std::max({2 * mean_edge, longest / 127.0, 1e-300});
  const CubeCells cells = cube_cells(vertices, used, cell, box, threads);
  const size_t nc = cells.keys.size();
  std::vector<uint32_t> representative(nc);
  detail::for_each_block(
      nc, threads,
      [&](size_t, size_t begin, size_t end) {
        for (size_t c = begin; c < end; ++c) {
          Point3 mean = Point3::Zero();
          for (uint32_t k = cells.start[c]; k < cells.start[c + 1]; ++k) mean += vertices[cells.vertices[k]];
          mean /= static_cast<double>(cells.start[c + 1] - cells.start[c]);
          double best = std::numeric_limits<double>::infinity();
          for (uint32_t k = cells.start[c]; k < cells.start[c + 1]; ++k) {
            const double d2 = (vertices[cells.vertices[k]] - mean).squaredNorm();
            if (d2 < best) best = d2, representative[c] = cells.vertices[k];
          }
        }
      },
      4096);
  std::vector<Point3> at_cells;
  if (!evaluate(
          nc, [&](size_t c) { return vertices[representative[c]]; },
          [&](size_t c) { return normals[representative[c]]; }, at_cells))
    return cancelled();
  // The cubes as the blend reads them (structure of arrays).
  std::vector<double> cube_data(8 * nc);
  double* const column = cube_data.data();
  for (size_t c = 0; c < nc; ++c) {
    const Point3& r = vertices[representative[c]];
    const Point3& value = at_cells[c];
    column[c] = r.x(), column[nc + c] = r.y(), column[2 * nc + c] = r.z();
    column[3 * nc + c] = value.x(), column[4 * nc + c] = value.y(), column[5 * nc + c] = value.z();
    column[6 * nc + c] = value.squaredNorm();
    column[7 * nc + c] = std::sqrt(column[6 * nc + c]);
  }
  const CubeArrays cube_arrays{column,          column + nc,     column + 2 * nc, column + 3 * nc, column + 4 * nc,
                               column + 5 * nc, column + 7 * nc, column + 6 * nc, 1 / cell};
  // Vertex v's value from the cubes `around` it: tent weights Π max(0, 1 − |r − v|/side), each cube's vector (its
  // tangent part in v's frame, squared length l2) as its cross weighted by w·|value| / l2² (one quotient; a part
  // below 1e-12 of |value|, about normal to v's plane, has no direction there to speak of, and no say); the mean
  // decoded (decode_direction_fast) and scaled by its length, zero below 1e-9. kPaper: the tent-weighted mean.
  // kLanes vertices of one cube at a time (blend_lanes); a lane that needs the scalar functions gets them.
  auto blend_cube = [&](const uint32_t* cube_vertices, size_t n, std::span<const int64_t> around) {
    for (size_t first = 0; first < n; first += kLanes) {
      const size_t lanes = std::min(kLanes, n - first);
      LaneVertices g;
      for (size_t j = 0; j < kLanes; ++j) {  // the spare lanes repeat the last vertex
        const uint32_t v = cube_vertices[first + std::min(j, lanes - 1)];
        g.gx[j] = vertices[v].x(), g.gy[j] = vertices[v].y(), g.gz[j] = vertices[v].z();
        g.nx[j] = normals[v].x(), g.ny[j] = normals[v].y(), g.nz[j] = normals[v].z();
      }
      LaneBlend out;
      frames_dispatch(g, out);
      for (size_t j = 0; j < lanes; ++j) {
        if (out.frame_ok[j] != 0) continue;
        const TangentFrame frame = tangent_frame(normals[cube_vertices[first + j]]);
        g.e1x[j] = frame.e1.x(), g.e1y[j] = frame.e1.y(), g.e1z[j] = frame.e1.z();
        g.e2x[j] = frame.e2.x(), g.e2y[j] = frame.e2.y(), g.e2z[j] = frame.e2.z();
      }
      if (averaging == Averaging::kPaper)
        blend_dispatch<Averaging::kPaper>(cube_arrays, around.data(), around.size(), g, out);
      else
        blend_dispatch<Averaging::kCross>(cube_arrays, around.data(), around.size(), g, out);
      for (size_t j = 0; j < lanes; ++j) {
        const uint32_t v = cube_vertices[first + j];
        if (normals[v].squaredNorm() == 0) continue;  // no tangent plane: zero
        if (out.decode_ok[j] == 0) {
          TangentFrame frame;
          frame.is_xy = false;
          frame.e1 = {g.e1x[j], g.e1y[j], g.e1z[j]}, frame.e2 = {g.e2x[j], g.e2y[j], g.e2z[j]};
          const Point2 mean(out.mx[j], out.my[j]);
          const double length = length_fast(mean);
          values[v] = length > 1e-9 ? Point3(length * frame.to_space(decode_direction_fast(mean, averaging)))
                                    : Point3(Point3::Zero());
          continue;
        }
        values[v] = {out.x[j], out.y[j], out.z[j]};
      }
    }
  };
  // Cube by cube, so that the cubes around a vertex's own are looked up once for all of its vertices.
  std::atomic<bool> stop{false};
  const detail::BlockControl block_control(control);
  constexpr size_t kBlockCubes = 64;
  const size_t blocks = detail::block_count(nc, kBlockCubes);
  detail::for_each_block(
      nc, threads,
      [&](size_t block, size_t begin, size_t end) {
        if (stop.load(std::memory_order_relaxed)) return;
        if (!block_control.keep_going(Stage::kField, block, blocks)) {
          stop = true;
          return;
        }
        for (size_t home = begin; home < end; ++home) {
          const CubeCells::Coordinates at = cells.coordinates_of(cells.keys[home]);
          std::array<int64_t, 27> around;  // the cubes around (and with) `home` that hold vertices, in dz, dy, dx order
          size_t count = 0;
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx)
                if (const int64_t c = cells.find({at[0] + dx, at[1] + dy, at[2] + dz}); c >= 0) around[count++] = c;
          blend_cube(cells.vertices.data() + cells.start[home], cells.start[home + 1] - cells.start[home],
                     std::span<const int64_t>(around.data(), count));
        }
      },
      kBlockCubes);
  if (stop) return cancelled();
  return Status::ok();
}

}  // namespace quadify
