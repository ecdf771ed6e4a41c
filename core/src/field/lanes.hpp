// Internal to the field module: arithmetic on vector lanes that gives each lane the bits of the scalar code. The
// loops that use it are written once as templates over the lane width W and compiled three times: for AVX-512, for
// AVX2 and for the x86-64 baseline (the widest the CPU runs is chosen at run time). The files that include it are
// compiled without fused multiply-adds (-ffp-contract=off: AVX-512 has them) and without errno (-fno-math-errno: a
// square root on lanes is then one instruction), so that every operation is IEEE-rounded lane by lane, in the
// scalar code's order: the same bits on every CPU and lane width.
//
// GCC 12 takes a select (`mask ? a : b`) whose mask combines two comparisons (`&`, or selects nested) lane by lane on
// AVX-512: each select here has one comparison, conditions being folded into the value compared.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace quadify::field_lanes {

constexpr size_t kLanes = 8;  // points taken together, whatever the width
using LaneValues = std::array<double, kLanes>;

template <size_t W>
struct Wide {
  typedef double V __attribute__((vector_size(8 * W)));
};

// The vector width the dispatchers run: 8, 4, or 0 for the baseline's code.
inline int lane_width() {
#if defined(__x86_64__)
  static const int width = __builtin_cpu_supports("avx512f") ? 8 : __builtin_cpu_supports("avx2") ? 4 : 0;
  return width;
#else
  return 0;
#endif
}

template <size_t W>
[[gnu::always_inline]] inline void lane_sqrt(typename Wide<W>::V& v) {
  for (size_t j = 0; j < W; ++j) v[j] = std::sqrt(v[j]);  // one vector instruction (-fno-math-errno)
}

// length_fast of (x, y) where its square is finite: a square root, where the square is normal as length_fast takes
// it, and where it is zero or subnormal too small for any threshold that reads it (hypot's answer, below 1e-154,
// fails them alike). A square that overflows is the caller's to catch.
template <size_t W>
[[gnu::always_inline]] inline void lane_length(const typename Wide<W>::V& x, const typename Wide<W>::V& y,
                                               typename Wide<W>::V& length) {
  length = x * x + y * y;
  lane_sqrt<W>(length);
}

// decode_direction_fast(m, kCross)'s two half angles, each a bisector (1 + u.x, u.y) / |·| ((0, 1) where that is
// not above 1e-12), on lanes where |m|² is finite: the unit direction (dx, dy), and `length` |m|. Where `length` is
// not above 1e-9 decode_direction_fast gives zero: the caller's to select.
template <size_t W>
[[gnu::always_inline]] inline void decode_cross_lanes(const typename Wide<W>::V& mx, const typename Wide<W>::V& my,
                                                      typename Wide<W>::V& length, typename Wide<W>::V& dx,
                                                      typename Wide<W>::V& dy) {
  using V = typename Wide<W>::V;
  const V zero = {}, one = zero + 1;
  V n1, lh, n2;
  lane_length<W>(mx, my, length);
  const V ux = mx / length, uy = my / length;
  const V b1x = one + ux, b1y = uy;
  lane_length<W>(b1x, b1y, n1);
  const auto long1 = n1 > zero + 1e-12;
  const V hx = long1 ? b1x / n1 : zero, hy = long1 ? b1y / n1 : one;
  lane_length<W>(hx, hy, lh);
  const V vx = hx / lh, vy = hy / lh;
  const V b2x = one + vx, b2y = vy;
  lane_length<W>(b2x, b2y, n2);
  const auto long2 = n2 > zero + 1e-12;
  dx = long2 ? b2x / n2 : zero, dy = long2 ? b2y / n2 : one;
}

}  // namespace quadify::field_lanes
