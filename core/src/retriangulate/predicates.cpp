// Shewchuk's orient2d and incircle: the floating-point filter of his stage A (error bounds of section 4.3) and the
// exact determinant from the inputs' coordinates (his orient2dexact and incircleexact). The expansion arithmetic
// (two_sum, two_product by Dekker's split, fast_expansion_sum_zeroelim, scale_expansion_zeroelim) needs
// round-to-nearest doubles without fused multiply-add: core/CMakeLists.txt compiles this file with
// -ffp-contract=off.
#include "retriangulate/predicates.hpp"

#include <cmath>

namespace quadify::detail {
namespace {

constexpr double kEpsilon = 0x1p-53;        // half an ulp of 1: the relative error of one rounding
constexpr double kSplitter = 0x1p27 + 1.0;  // splits a double into two 26-bit halves
constexpr double kOrientBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;
constexpr double kIncircleBound = (10.0 + 96.0 * kEpsilon) * kEpsilon;

// x + y == a + b exactly, x the rounded sum.
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double b_virtual = x - a;
  const double a_virtual = x - b_virtual;
  y = (a - a_virtual) + (b - b_virtual);
}
// As two_sum, for |a| >= |b|.
inline void fast_two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  y = b - (x - a);
}
inline void split(double a, double& hi, double& lo) {
  const double c = kSplitter * a;
  hi = c - (c - a);
  lo = a - hi;
}
// x + y == a · b exactly, with b already split.
inline void two_product_presplit(double a, double b, double b_hi, double b_lo, double& x, double& y) {
  x = a * b;
  double a_hi, a_lo;
  split(a, a_hi, a_lo);
  const double err1 = x - a_hi * b_hi;
  const double err2 = err1 - a_lo * b_hi;
  const double err3 = err2 - a_hi * b_lo;
  y = a_lo * b_lo - err3;
}
inline void two_product(double a, double b, double& x, double& y) {
  double b_hi, b_lo;
  split(b, b_hi, b_lo);
  two_product_presplit(a, b, b_hi, b_lo, x, y);
}

// An expansion: a sum of nonoverlapping doubles, smallest magnitude first, zeros removed (at least one component;
// a lone 0 is zero). Its sign is its last component's.
template <int N>
struct Expansion {
  double c[N];
  int size = 0;
  double sign() const { return c[size - 1]; }
};

// a · b − c · d, exactly (4 components or fewer).
Expansion<4> cross_difference(double a, double b, double c, double d) {
  double p1, p0, q1, q0;
  two_product(a, b, p1, p0);
  two_product(c, d, q1, q0);
  // (p1 + p0) − (q1 + q0), Shewchuk's Two_Two_Diff.
  double i, x0, j, x1, k, y0, y1;
  two_sum(p0, -q0, i, x0);
  two_sum(p1, i, j, k);
  two_sum(k, -q1, i, x1);
  two_sum(j, i, y1, y0);
  Expansion<4> e;
  for (double v : {x0, x1, y0, y1})
    if (v != 0.0) e.c[e.size++] = v;
  if (e.size == 0) e.c[e.size++] = 0.0;
  return e;
}

template <int N>
Expansion<N> negated(Expansion<N> e) {
  for (int i = 0; i < e.size; ++i) e.c[i] = -e.c[i];
  return e;
}

// e + f, exactly (Shewchuk's fast_expansion_sum_zeroelim).
template <int M, int N>
Expansion<M + N> sum(const Expansion<M>& e, const Expansion<N>& f) {
  Expansion<M + N> h;
  int ei = 0, fi = 0;
  double e_now = e.c[0], f_now = f.c[0];
  double q;
  // Takes the smaller-magnitude next component of e or f.
  auto take_e = [&] { return fi == f.size || (ei < e.size && ((f_now > e_now) == (f_now > -e_now))); };
  auto next = [&]() {
    double v;
    if (take_e()) {
      v = e_now;
      if (++ei < e.size) e_now = e.c[ei];
    } else {
      v = f_now;
      if (++fi < f.size) f_now = f.c[fi];
    }
    return v;
  };
  q = next();
  double q_new, hh;
  if (ei < e.size && fi < f.size) {
    fast_two_sum(next(), q, q_new, hh);
    q = q_new;
    if (hh != 0.0) h.c[h.size++] = hh;
  }
  while (ei < e.size || fi < f.size) {
    two_sum(q, next(), q_new, hh);
    q = q_new;
    if (hh != 0.0) h.c[h.size++] = hh;
  }
  if (q != 0.0 || h.size == 0) h.c[h.size++] = q;
  return h;
}

// e · b, exactly (Shewchuk's scale_expansion_zeroelim).
template <int N>
Expansion<2 * N> scaled(const Expansion<N>& e, double b) {
  Expansion<2 * N> h;
  double b_hi, b_lo;
  split(b, b_hi, b_lo);
  double q, hh;
  two_product_presplit(e.c[0], b, b_hi, b_lo, q, hh);
  if (hh != 0.0) h.c[h.size++] = hh;
  for (int i = 1; i < e.size; ++i) {
    double p1, p0, s;
    two_product_presplit(e.c[i], b, b_hi, b_lo, p1, p0);
    two_sum(q, p0, s, hh);
    if (hh != 0.0) h.c[h.size++] = hh;
    fast_two_sum(p1, s, q, hh);
    if (hh != 0.0) h.c[h.size++] = hh;
  }
  if (q != 0.0 || h.size == 0) h.c[h.size++] = q;
  return h;
}

// lift · orientation with lift = x² + y² of the point (x, y), exactly.
Expansion<96> lifted(const Expansion<12>& orientation, double x, double y) {
  return sum(scaled(scaled(orientation, x), x), scaled(scaled(orientation, y), y));
}

}  // namespace

double orient2d_exact(const Point2& a, const Point2& b, const Point2& c) {
  const double ax = a.x(), ay = a.y(), bx = b.x(), by = b.y(), cx = c.x(), cy = c.y();
  const auto a_terms = cross_difference(ax, by, ax, cy);
  const auto b_terms = cross_difference(bx, cy, bx, ay);
  const auto c_terms = cross_difference(cx, ay, cx, by);
  return sum(sum(a_terms, b_terms), c_terms).sign();
}

double orient2d(const Point2& a, const Point2& b, const Point2& c) {
  const double left = (a.x() - c.x()) * (b.y() - c.y());
  const double right = (a.y() - c.y()) * (b.x() - c.x());
  const double det = left - right;
  double det_sum;
  if (left > 0.0) {
    if (right <= 0.0) return det;
    det_sum = left + right;
  } else if (left < 0.0) {
    if (right >= 0.0) return det;
    det_sum = -left - right;
  } else {
    return det;
  }
  const double bound = kOrientBound * det_sum;
  if (det >= bound || -det >= bound) return det;
  return orient2d_exact(a, b, c);
}

double incircle_exact(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double ax = a.x(), ay = a.y(), bx = b.x(), by = b.y(), cx = c.x(), cy = c.y(), dx = d.x(), dy = d.y();
  // xy = x.x · y.y − y.x · x.y for every pair, and each triple's orientation as a sum of three of them.
  const auto ab = cross_difference(ax, by, bx, ay);
  const auto bc = cross_difference(bx, cy, cx, by);
  const auto cd = cross_difference(cx, dy, dx, cy);
  const auto da = cross_difference(dx, ay, ax, dy);
  const auto ac = cross_difference(ax, cy, cx, ay);
  const auto bd = cross_difference(bx, dy, dx, by);
  const auto cda = sum(sum(cd, da), ac);           // orient(c, d, a)
  const auto dab = sum(sum(da, ab), bd);           // orient(d, a, b)
  const auto abc = sum(sum(ab, bc), negated(ac));  // orient(a, b, c)
  const auto bcd = sum(sum(bc, cd), negated(bd));  // orient(b, c, d)
  // The lifted 4×4 determinant expanded along the lift column.
  const auto ab_det = sum(lifted(bcd, ax, ay), negated(lifted(cda, bx, by)));
  const auto cd_det = sum(lifted(dab, cx, cy), negated(lifted(abc, dx, dy)));
  return sum(ab_det, cd_det).sign();
}

double incircle(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y();
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double a_lift = adx * adx + ady * ady;
  const double b_lift = bdx * bdx + bdy * bdy;
  const double c_lift = cdx * cdx + cdy * cdy;
  const double det = a_lift * (bdxcdy - cdxbdy) + b_lift * (cdxady - adxcdy) + c_lift * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * a_lift +
                           (std::abs(cdxady) + std::abs(adxcdy)) * b_lift +
                           (std::abs(adxbdy) + std::abs(bdxady)) * c_lift;
  const double bound = kIncircleBound * permanent;
  if (det > bound || -det > bound) return det;
  return incircle_exact(a, b, c, d);
}

}  // namespace quadify::detail
