// Internal: eqs. 6 and 7 of quads in the plane on SIMD lanes (GCC's vector extensions, W doubles side by side), each
// lane the arithmetic of one quad in the order quality.cpp's scalar functions take it, so that a lane's bits are that
// quad's; and the dispatch that runs a kernel on the widest lanes worth running. Used by the planar and the surface
// scoring (a surface quad is scored in its frame's plane). A file that includes it is compiled without fused
// multiply-adds and without errno (core/CMakeLists.txt), as field/lanes.hpp says.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "field/lanes.hpp"
#include "quadify/quality.hpp"

// Every function with vector arguments is internal and inlined: no ABI to keep.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace quadify::detail::quad_lanes {

template <size_t W>
struct Lanes {
  using V = typename field_lanes::Wide<W>::V;
  typedef int64_t M __attribute__((vector_size(8 * W)));  // a comparison's lanes: −1 true, 0 false
};

template <typename V>
[[gnu::always_inline]] inline V lane_sqrt(V v) {  // field_lanes::lane_sqrt, by value
  field_lanes::lane_sqrt<sizeof(V) / sizeof(double)>(v);
  return v;
}

// geometric_irregularity (eq. 6, quality.cpp) of quads in the plane on lanes: the quad's sides (quad_sides), their unit
// left normals and lines, the strict convexity test, the corner triangles' largest circumradius, the smallest circle
// tangent to three sides; 1 where the scalar function returns 1 early.
template <typename V, typename M>
[[gnu::always_inline]] inline V geometric_irregularity(const std::array<V, 4>& u, const std::array<V, 4>& v) {
  constexpr double kSqrt2 = 1.4142135623730951;
  const V zero = {}, one = zero + 1, infinity = zero + std::numeric_limits<double>::infinity();
  M one_early = zero != zero;
  std::array<V, 4> eu, ev, length, nu, nv, offset, turn;
  for (int k = 0; k < 4; ++k) {
    eu[k] = u[(k + 1) % 4] - u[k], ev[k] = v[(k + 1) % 4] - v[k];
    length[k] = lane_sqrt(eu[k] * eu[k] + ev[k] * ev[k]);
  }
  for (int k = 0; k < 4; ++k) {
    one_early |= ~(length[k] > zero);
    nu[k] = -(ev[k] / length[k]), nv[k] = eu[k] / length[k];  // turn_left(e / |e|)
    offset[k] = nu[k] * (u[k] - u[0]) + nv[k] * (v[k] - v[0]);
  }
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    turn[k] = eu[k] * ev[k1] - ev[k] * eu[k1];
    one_early |= ~(turn[k] > kStrictConvexity * length[k] * length[k1]);
  }
  const V du0 = u[2] - u[0], dv0 = v[2] - v[0], du1 = u[3] - u[1], dv1 = v[3] - v[1];
  const V diagonal[2] = {lane_sqrt(du0 * du0 + dv0 * dv0), lane_sqrt(du1 * du1 + dv1 * dv1)};
  V R = zero;
  for (int k = 0; k < 4; ++k) {  // circumradius_from_sides; std::max
    const V abs_turn = turn[k] < zero ? -turn[k] : turn[k];
    const V radius = turn[k] == zero ? infinity : length[k] * length[(k + 1) % 4] * diagonal[k % 2] / (2 * abs_turn);
    R = R < radius ? radius : R;
  }
  V r = infinity;
  for (int k = 0; k < 4; ++k) {  // tangent_radius_of_lines (NaN where singular); std::min over the positive ones
    const int k1 = (k + 1) % 4, k2 = (k + 2) % 4;
    const V m0 = nu[k1] * nv[k2] - nv[k1] * nu[k2], m1 = nu[k] * nv[k2] - nv[k] * nu[k2],
            m2 = nu[k] * nv[k1] - nv[k] * nu[k1];
    const V det = -(m0 - m1 + m2);
    const V abs_det = det < zero ? -det : det;
    const V rk = (offset[k] * m0 - offset[k1] * m1 + offset[k2] * m2) / det;
    r = (abs_det > zero + 1e-12) & (rk > zero) & (rk < r) ? rk : r;
  }
  one_early |= ~((R - R == zero) & (r - r == zero));  // not finite
  V e_g = one - kSqrt2 * r / R;
  e_g = e_g < zero ? zero : (one < e_g ? one : e_g);  // std::clamp
  return one_early ? one : e_g;
}

// directionality_error (eq. 7, quality.cpp) of quads in the plane on lanes, along (du, dv) and (−dv, du): 0 without a
// direction, 1 with a side of length 0.
template <typename V, typename M>
[[gnu::always_inline]] inline V directionality_error(const std::array<V, 4>& u, const std::array<V, 4>& v, const V& du,
                                                     const V& dv) {
  constexpr double kSqrt2 = 1.4142135623730951;
  const V zero = {}, one = zero + 1;
  V sum = zero;
  M side_of_length_0 = zero != zero;
  for (int k = 0; k < 4; ++k) {
    const V eu = u[(k + 1) % 4] - u[k], ev = v[(k + 1) % 4] - v[k];
    const V side = lane_sqrt(eu * eu + ev * ev);
    side_of_length_0 |= side == zero;
    const V along = eu * du + ev * dv, across = eu * -dv + ev * du;
    const V abs_along = along < zero ? -along : along, abs_across = across < zero ? -across : across;
    sum = sum + (abs_along < abs_across ? abs_across : abs_along) / side;  // std::max
  }
  V e_d = (2 + kSqrt2) * (one - sum / 4);
  e_d = e_d < zero ? zero : (one < e_d ? one : e_d);  // std::clamp
  e_d = side_of_length_0 ? one : e_d;
  return du * du + dv * dv == zero ? zero : e_d;
}

// Kernel::run<W>(args…) on AVX2's lanes of 4 where the CPU has them, else on the baseline's 2; or on `width` (a test's
// choice). Not AVX-512's 8, which were slower on this project's machine (docs/PERFORMANCE.md, scoring9d).
template <typename Kernel, typename... Args>
void in_lanes_baseline(const Args&... args) {
  Kernel::template run<2>(args...);
}
#if defined(__x86_64__)
template <typename Kernel, typename... Args>
[[gnu::target("avx2")]] void in_lanes_avx2(const Args&... args) {
  Kernel::template run<4>(args...);
}
#endif
template <typename Kernel, typename... Args>
void in_lanes(int width, const Args&... args) {
#if defined(__x86_64__)
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  if (has_avx2 && width != 2) return in_lanes_avx2<Kernel>(args...);
#endif
  in_lanes_baseline<Kernel>(args...);
}

}  // namespace quadify::detail::quad_lanes
