// The exact predicates (core/src/retriangulate/predicates.*) against integer arithmetic in __int128, and the
// constrained Delaunay triangulation (core/src/retriangulate/cdt.*) checked for its defining properties with the
// exact predicates, and against a brute-force Delaunay triangulation on small inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "point_sets.hpp"
#include "retriangulate/cdt.hpp"
#include "retriangulate/predicates.hpp"

namespace quadify::detail {
namespace {

using Segment = std::array<Index, 2>;
__extension__ typedef __int128 Int128;  // GCC's 128-bit integers: the exact reference

int sign(double v) { return (v > 0) - (v < 0); }
int sign(Int128 v) { return (v > 0) - (v < 0); }

// ------------------------------------------------------------------------------------------------------------
// Predicates

// Orientation of integer points, exactly (|coordinates| < 2^60: differences < 2^61, products < 2^122).
Int128 orient_int(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t cx, int64_t cy) {
  return static_cast<Int128>(ax - cx) * (by - cy) - static_cast<Int128>(ay - cy) * (bx - cx);
}

// The lifted incircle determinant of integer points, exactly (differences < 2^25: lifts < 2^51, cofactors < 2^51,
// terms < 2^102).
Int128 incircle_int(const std::array<int64_t, 8>& c) {
  const int64_t adx = c[0] - c[6], ady = c[1] - c[7], bdx = c[2] - c[6], bdy = c[3] - c[7];
  const int64_t cdx = c[4] - c[6], cdy = c[5] - c[7];
  const Int128 a_lift = static_cast<Int128>(adx) * adx + static_cast<Int128>(ady) * ady;
  const Int128 b_lift = static_cast<Int128>(bdx) * bdx + static_cast<Int128>(bdy) * bdy;
  const Int128 c_lift = static_cast<Int128>(cdx) * cdx + static_cast<Int128>(cdy) * cdy;
  return a_lift * (static_cast<Int128>(bdx) * cdy - static_cast<Int128>(cdx) * bdy) +
         b_lift * (static_cast<Int128>(cdx) * ady - static_cast<Int128>(adx) * cdy) +
         c_lift * (static_cast<Int128>(adx) * bdy - static_cast<Int128>(bdx) * ady);
}

// The textbook formulas in plain double: what the exact predicates must do better than.
double naive_orient(const Point2& a, const Point2& b, const Point2& c) {
  return (a.x() - c.x()) * (b.y() - c.y()) - (a.y() - c.y()) * (b.x() - c.x());
}
double naive_incircle(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y(), bdx = b.x() - d.x(), bdy = b.y() - d.y();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y();
  return (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
         (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
}

// Kettner et al.'s example ("Classroom examples of robustness problems", 2008): a = (0.5 + i·u, 0.5 + j·u) with
// u = 2^-53 (the ulp of 0.5), b = (12, 12), c = (24, 24): a is within a few ulps of the line bc, and the naive
// formula's sign is wrong on much of the 256 × 256 grid. Times 2^53 every coordinate is an integer, so Int128
// gives the exact sign.
TEST(Predicates, OrientExactOnPointsUlpsFromALine) {
  const double u = std::ldexp(1.0, -53);
  const int64_t scale = int64_t{1} << 53;
  int naive_wrong = 0;
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j) {
      const Point2 a(0.5 + i * u, 0.5 + j * u), b(12, 12), c(24, 24);
      const int exact = sign(orient_int(scale / 2 + i, scale / 2 + j, 12 * scale, 12 * scale, 24 * scale, 24 * scale));
      ASSERT_EQ(sign(orient2d(a, b, c)), exact) << i << ", " << j;
      ASSERT_EQ(sign(orient2d_exact(a, b, c)), exact) << i << ", " << j;
      // Every cyclic order, and the reversed one, agrees.
      ASSERT_EQ(sign(orient2d(b, c, a)), exact);
      ASSERT_EQ(sign(orient2d(c, b, a)), -exact);
      naive_wrong += sign(naive_orient(a, b, c)) != exact;
    }
  EXPECT_GT(naive_wrong, 1000);  // the inputs are ones where double alone fails
}

// Points a, b with integer coordinates up to 2^57 (doubles that large are integers), and c = a + k/8 · (b − a)
// rounded to double: on the line or moved off it by the rounding alone (at most 2^6), while the naive formula's
// error is about 2^-53 · |b − a|² ≈ 2^60.
TEST(Predicates, OrientExactOnNearlyCollinearIntegers) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> coordinate(-(int64_t{1} << 57), int64_t{1} << 57);
  std::uniform_int_distribution<int64_t> eighths(-8, 16);
  auto as_double = [](int64_t v) { return static_cast<double>(v); };
  int naive_wrong = 0, zeros = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    const Point2 a(as_double(coordinate(rng)), as_double(coordinate(rng)));
    const Point2 b(as_double(coordinate(rng)), as_double(coordinate(rng)));
    const auto ax = int64_t(a.x()), ay = int64_t(a.y()), bx = int64_t(b.x()), by = int64_t(b.y());
    const int64_t k = eighths(rng);
    const Point2 c(as_double(ax + (bx - ax) / 8 * k), as_double(ay + (by - ay) / 8 * k));
    const int exact = sign(orient_int(ax, ay, bx, by, int64_t(c.x()), int64_t(c.y())));
    ASSERT_EQ(sign(orient2d(a, b, c)), exact) << trial;
    ASSERT_EQ(sign(orient2d_exact(a, b, c)), exact) << trial;
    naive_wrong += sign(naive_orient(a, b, c)) != exact;
    zeros += exact == 0;
  }
  EXPECT_GT(naive_wrong, 100);
  EXPECT_GT(zeros, 100);
}

// The corners of rotated rectangles with integer corners (p, p + u, p + u + v, p + v with v ⟂ u), cocircular
// exactly, the fourth moved by -1..1 on each axis, far from the origin: the naive double determinant's terms are
// about 2^90 and it misses the zeros (and would misjudge any sign as small as its rounding).
TEST(Predicates, IncircleExactOnNearlyCocircularIntegers) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int64_t> offset(-(int64_t{1} << 23), int64_t{1} << 23);
  std::uniform_int_distribution<int64_t> direction(-1024, 1024), length(1, 1024), nudge(-1, 1);
  int naive_wrong = 0, zeros = 0, inside = 0, outside = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    const int64_t px = offset(rng), py = offset(rng), s = direction(rng), t = direction(rng);
    if (s == 0 && t == 0) continue;
    const int64_t k1 = length(rng), k2 = length(rng);
    const int64_t ux = k1 * s, uy = k1 * t, vx = -k2 * t, vy = k2 * s;
    const std::array<int64_t, 8> corners = {px, py, px + ux, py + uy, px + ux + vx, py + uy + vy, px + vx, py + vy};
    // Three corners in counter-clockwise order, and the remaining one, nudged.
    const int skip = static_cast<int>(rng() % 4);
    std::array<int64_t, 8> c{};
    for (int i = 0, j = 0; i < 4; ++i)
      if (i != skip) c[2 * j] = corners[2 * i], c[2 * j + 1] = corners[2 * i + 1], ++j;
    c[6] = corners[2 * skip] + nudge(rng), c[7] = corners[2 * skip + 1] + nudge(rng);
    auto at = [&](int i) { return Point2(static_cast<double>(c[2 * i]), static_cast<double>(c[2 * i + 1])); };
    const Point2 a = at(0), b = at(1), cc = at(2), d = at(3);
    const int exact = sign(incircle_int(c));
    ASSERT_EQ(sign(incircle(a, b, cc, d)), exact) << trial;
    ASSERT_EQ(sign(incircle_exact(a, b, cc, d)), exact) << trial;
    // The same circle from b, c, a: the determinant is invariant under cyclic order, and negated by a swap.
    ASSERT_EQ(sign(incircle(b, cc, a, d)), exact);
    ASSERT_EQ(sign(incircle(b, a, cc, d)), -exact);
    naive_wrong += sign(naive_incircle(a, b, cc, d)) != exact;
    zeros += exact == 0, inside += exact > 0, outside += exact < 0;
  }
  EXPECT_GT(naive_wrong, 1000);
  EXPECT_GT(zeros, 1000);
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
}

// Points of an integer grid are cocircular by the thousand (every rectangle's corners): incircle is exactly zero
// on them and its sign right beside them, after the grid is scaled by a power of two and shifted by a fraction that
// makes the differences round in double.
TEST(Predicates, IncircleOnGridPointsShiftedOffTheIntegers) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(-20, 20);
  const double shift = 1e6 + 0.1;  // not a dyadic fraction: the sums below round, but identically for all points
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<int64_t, 8> c{};
    for (auto& v : c) v = cell(rng);
    if (orient_int(c[0], c[1], c[2], c[3], c[4], c[5]) <= 0) continue;  // a, b, c counter-clockwise only
    // x·2^-10 + shift rounds to a multiple of 2^-33 (the ulp at 10^6): the points are then exactly those
    // multiples, which times 2^33 are integers again.
    std::array<Point2, 4> p;
    std::array<int64_t, 8> scaled{};
    for (int i = 0; i < 4; ++i) {
      p[i] = Point2(std::ldexp(double(c[2 * i]), -10) + shift, std::ldexp(double(c[2 * i + 1]), -10) + shift);
      scaled[2 * i] = std::llround(std::ldexp(p[i].x() - 1e6, 33));
      scaled[2 * i + 1] = std::llround(std::ldexp(p[i].y() - 1e6, 33));
    }
    const int exact = sign(incircle_int(scaled));
    ASSERT_EQ(sign(incircle(p[0], p[1], p[2], p[3])), exact) << trial;
    ASSERT_EQ(sign(incircle_exact(p[0], p[1], p[2], p[3])), exact) << trial;
  }
}

// d = (i·u, j·u) with u = 2^-60, against the circle through (1, 0), (1, 1), (0, 1) (and the origin): the
// differences 1 − i·u round, so neither the filter nor exact differences decide and the full expansion does. d is
// inside iff x + y > x² + y²: for |i|, |j| <= 8 the sign of i + j, and outside when i + j = 0 (except d = 0).
TEST(Predicates, IncircleExactWhereTheDifferencesRound) {
  const double u = std::ldexp(1.0, -60);
  const Point2 a(1, 0), b(1, 1), c(0, 1);
  int naive_wrong = 0;
  for (int i = -8; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j) {
      const Point2 d(i * u, j * u);
      const int expected = i + j != 0 ? sign(double(i + j)) : (i == 0 ? 0 : -1);
      ASSERT_EQ(sign(incircle(a, b, c, d)), expected) << i << ", " << j;
      ASSERT_EQ(sign(incircle_exact(a, b, c, d)), expected) << i << ", " << j;
      naive_wrong += sign(naive_incircle(a, b, c, d)) != expected;
    }
  EXPECT_GT(naive_wrong, 100);
}

// ------------------------------------------------------------------------------------------------------------
// The triangulation

// Points on the boundary of the convex hull (corners and points inside its sides), by Andrew's monotone chain with
// exact orientation: the b of Euler's count 2n − b − 2.
size_t hull_boundary_points(const std::vector<Point2>& points) {
  std::vector<Index> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Index i, Index j) {
    return points[i].x() != points[j].x() ? points[i].x() < points[j].x() : points[i].y() < points[j].y();
  });
  // Keeps collinear points: pops only on a strict right turn.
  auto chain = [&](auto begin, auto end) {
    std::vector<Index> c;
    for (auto it = begin; it != end; ++it) {
      while (c.size() >= 2 && orient2d_exact(points[c[c.size() - 2]], points[c.back()], points[*it]) < 0) c.pop_back();
      c.push_back(*it);
    }
    return c;
  };
  const std::vector<Index> lower = chain(order.begin(), order.end());
  const std::vector<Index> upper = chain(order.rbegin(), order.rend());
  std::set<Index> boundary(lower.begin(), lower.end());
  boundary.insert(upper.begin(), upper.end());
  return boundary.size();
}

double hull_area(const std::vector<Point2>& points) {
  std::vector<Index> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Index i, Index j) {
    return points[i].x() != points[j].x() ? points[i].x() < points[j].x() : points[i].y() < points[j].y();
  });
  std::vector<Index> h;
  for (int pass = 0; pass < 2; ++pass) {
    const size_t floor = h.size();
    for (Index i : order) {
      while (h.size() >= floor + 2 && orient2d_exact(points[h[h.size() - 2]], points[h.back()], points[i]) <= 0)
        h.pop_back();
      h.push_back(i);
    }
    h.pop_back();
    std::reverse(order.begin(), order.end());
  }
  double area = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    const Point2 &p = points[h[i]], &q = points[h[(i + 1) % h.size()]];
    area += p.x() * q.y() - p.y() * q.x();
  }
  return area / 2;
}

// Every property the header promises, checked with the exact predicates.
void expect_constrained_delaunay(const std::vector<Point2>& points, const std::vector<Segment>& segments,
                                 const Triangulation& tri) {
  const size_t count = tri.triangles.size();
  ASSERT_EQ(tri.neighbor.size(), count);
  ASSERT_EQ(tri.constrained.size(), count);
  // Every triangle counter-clockwise with area > 0, every point a corner.
  std::vector<uint8_t> used(points.size(), 0);
  double area = 0;
  for (size_t t = 0; t < count; ++t) {
    const auto& v = tri.triangles[t];
    for (Index i : v) ASSERT_LT(i, points.size());
    ASSERT_GT(orient2d_exact(points[v[0]], points[v[1]], points[v[2]]), 0) << "triangle " << t;
    for (Index i : v) used[i] = 1;
    area += (points[v[1]] - points[v[0]]).x() * (points[v[2]] - points[v[0]]).y() -
            (points[v[1]] - points[v[0]]).y() * (points[v[2]] - points[v[0]]).x();
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), 1), long(points.size()));
  // Euler on a triangulated disk whose boundary holds b points: 2n − b − 2 triangles.
  EXPECT_EQ(count, 2 * points.size() - hull_boundary_points(points) - 2);
  // The triangles cover the hull: their areas sum to its area (no overlap, given the count and orientation).
  const double hull = hull_area(points);
  EXPECT_NEAR(area / 2, hull, 1e-9 * std::abs(hull));
  // Sides: each directed side once, neighbours symmetric and across the reversed side, constrained flags equal on
  // both sides.
  std::map<std::pair<Index, Index>, std::pair<size_t, int>> side_at;
  for (size_t t = 0; t < count; ++t)
    for (int k = 0; k < 3; ++k) {
      const auto key = std::make_pair(tri.triangles[t][k], tri.triangles[t][(k + 1) % 3]);
      ASSERT_TRUE(side_at.emplace(key, std::make_pair(t, k)).second) << "side repeated in triangle " << t;
    }
  size_t hull_sides = 0;
  for (size_t t = 0; t < count; ++t)
    for (int k = 0; k < 3; ++k) {
      const Index a = tri.triangles[t][k], b = tri.triangles[t][(k + 1) % 3];
      const auto twin = side_at.find({b, a});
      const int32_t u = tri.neighbor[t][k];
      if (twin == side_at.end()) {
        ASSERT_EQ(u, kNone) << "triangle " << t << " side " << k;
        ++hull_sides;
        continue;
      }
      ASSERT_EQ(u, int32_t(twin->second.first)) << "triangle " << t << " side " << k;
      ASSERT_EQ(tri.neighbor[u][twin->second.second], int32_t(t));
      ASSERT_EQ(tri.constrained[t][k], tri.constrained[u][twin->second.second]);
    }
  EXPECT_EQ(hull_sides, hull_boundary_points(points));
  // Constrained sides are exactly the segments (no point lies inside a valid segment, so each is one side).
  std::set<std::pair<Index, Index>> wanted;
  for (const Segment& s : segments) wanted.insert({std::min(s[0], s[1]), std::max(s[0], s[1])});
  std::set<std::pair<Index, Index>> marked;
  for (size_t t = 0; t < count; ++t)
    for (int k = 0; k < 3; ++k)
      if (tri.constrained[t][k]) {
        const Index a = tri.triangles[t][k], b = tri.triangles[t][(k + 1) % 3];
        marked.insert({std::min(a, b), std::max(a, b)});
      }
  EXPECT_EQ(marked, wanted);
  // Locally Delaunay across every interior side on no segment: the opposite corner not strictly inside the
  // circumcircle (which, for all sides, makes the triangulation constrained Delaunay).
  for (size_t t = 0; t < count; ++t)
    for (int k = 0; k < 3; ++k) {
      const int32_t u = tri.neighbor[t][k];
      if (u == kNone || tri.constrained[t][k]) continue;
      const auto& v = tri.triangles[t];
      const auto& w = tri.triangles[u];
      Index opposite = w[0] + w[1] + w[2] - v[k] - v[(k + 1) % 3];
      ASSERT_LE(incircle_exact(points[v[0]], points[v[1]], points[v[2]], points[opposite]), 0)
          << "triangle " << t << " side " << k;
    }
}

Triangulation triangulate(const std::vector<Point2>& points, const std::vector<Segment>& segments = {}) {
  Triangulation tri;
  const Status status = constrained_delaunay(points, segments, nullptr, tri);
  EXPECT_TRUE(status.is_ok()) << status.message();
  return tri;
}

std::vector<Point2> random_points(size_t n, uint32_t seed) { return testing::random_point_set(n, seed).points; }

std::vector<Point2> grid_points(int nx, int ny, uint32_t seed) {
  std::vector<Point2> points;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) points.emplace_back(0.1 * i, 0.1 * j);
  std::shuffle(points.begin(), points.end(), std::mt19937(seed));
  return points;
}

// Whether the closed segments pq and rs cross at a point inside both (sharing an endpoint is not crossing).
bool segments_cross(const Point2& p, const Point2& q, const Point2& r, const Point2& s) {
  const int o1 = sign(orient2d_exact(p, q, r)), o2 = sign(orient2d_exact(p, q, s));
  const int o3 = sign(orient2d_exact(r, s, p)), o4 = sign(orient2d_exact(r, s, q));
  if (p == r || p == s || q == r || q == s) {
    // Shared endpoint: they overlap only when collinear and pointing the same way.
    if (o1 != 0 || o2 != 0) return false;
    const Point2 shared = (p == r || p == s) ? p : q;
    const Point2 a = shared == p ? q : p, b = shared == r ? s : r;
    return (a - shared).dot(b - shared) > 0;
  }
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  auto on = [](const Point2& a, const Point2& b, const Point2& c) {  // c on closed segment ab, given collinear
    return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
           c.y() <= std::max(a.y(), b.y());
  };
  return (o1 == 0 && on(p, q, r)) || (o2 == 0 && on(p, q, s)) || (o3 == 0 && on(r, s, p)) || (o4 == 0 && on(r, s, q));
}

// Random segments between the points, in every direction, kept when they pass through no point and cross no
// segment kept before (checked by brute force), up to `wanted` of them, longest first up to `max_length`.
std::vector<Segment> random_segments(const std::vector<Point2>& points, size_t wanted, double max_length,
                                     uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<Index> pick(0, Index(points.size() - 1));
  std::vector<Segment> kept;
  for (int tries = 0; tries < 200 * int(wanted) && kept.size() < wanted; ++tries) {
    const Index a = pick(rng), b = pick(rng);
    if (a == b || (points[a] - points[b]).norm() > max_length) continue;
    bool ok = true;
    for (size_t i = 0; i < points.size() && ok; ++i)
      if (i != a && i != b && orient2d_exact(points[a], points[b], points[i]) == 0 &&
          (points[i] - points[a]).dot(points[i] - points[b]) < 0)
        ok = false;
    for (const Segment& s : kept)
      if (ok && segments_cross(points[a], points[b], points[s[0]], points[s[1]])) ok = false;
    if (ok) kept.push_back({a, b});
  }
  return kept;
}

TEST(ConstrainedDelaunay, RandomPointsMatchBruteForceDelaunay) {
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    const std::vector<Point2> points = random_points(5 + seed % 20, seed);
    const Triangulation tri = triangulate(points);
    expect_constrained_delaunay(points, {}, tri);
    // Second method: in general position (random doubles) the Delaunay triangulation is the set of triangles
    // whose circumcircle holds no other point, inside or on it.
    std::set<std::array<Index, 3>> brute;
    const Index n = Index(points.size());
    for (Index a = 0; a < n; ++a)
      for (Index b = a + 1; b < n; ++b)
        for (Index c = b + 1; c < n; ++c) {
          const double o = orient2d_exact(points[a], points[b], points[c]);
          ASSERT_NE(o, 0);
          const Index p = a, q = o > 0 ? b : c, r = o > 0 ? c : b;
          bool empty = true;
          for (Index d = 0; d < n && empty; ++d)
            if (d != a && d != b && d != c && incircle_exact(points[p], points[q], points[r], points[d]) >= 0)
              empty = false;
          if (empty) brute.insert({a, b, c});
        }
    std::set<std::array<Index, 3>> ours;
    for (auto v : tri.triangles) {
      std::sort(v.begin(), v.end());
      ours.insert(v);
    }
    EXPECT_EQ(ours, brute) << "seed " << seed;
  }
}

TEST(ConstrainedDelaunay, ManyRandomPoints) {
  const std::vector<Point2> points = random_points(20000, 5);
  expect_constrained_delaunay(points, {}, triangulate(points));
}

TEST(ConstrainedDelaunay, GridPointsCocircularEverywhere) {
  for (auto [nx, ny] : {std::pair{2, 2}, {3, 2}, {7, 7}, {40, 25}, {1, 5}}) {
    if (nx == 1) continue;  // collinear: see AllOnOneLine
    const std::vector<Point2> points = grid_points(nx, ny, nx * 100 + ny);
    expect_constrained_delaunay(points, {}, triangulate(points));
  }
}

TEST(ConstrainedDelaunay, PointsInsideHullSidesAndOnTheLineOfTheFirstTwo) {
  // Many points on the x-axis first (the first triangle waits for a point off their line), then points above,
  // some on the hull's sides.
  std::vector<Point2> points;
  for (int i = 0; i < 10; ++i) points.emplace_back(i, 0);
  for (int i = 1; i < 10; ++i) points.emplace_back(9 - i * 0.5, i * 0.5);
  points.emplace_back(3, 2);
  points.emplace_back(-1, 0);  // on the x-axis, beyond the first points
  expect_constrained_delaunay(points, {}, triangulate(points));
}

TEST(ConstrainedDelaunay, SegmentsInEveryDirectionOnRandomPoints) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    const std::vector<Point2> points = random_points(40 + 10 * seed, seed);
    const std::vector<Segment> segments = random_segments(points, 10 + seed, seed % 2 ? 3.0 : 0.6, seed + 99);
    ASSERT_GE(segments.size(), 5u);
    const Triangulation tri = triangulate(points, segments);
    expect_constrained_delaunay(points, segments, tri);
    // Second method: a point strictly inside a triangle's circumcircle must be hidden from the triangle by a
    // segment (the segment from the triangle's centroid to it crosses one).
    for (const auto& v : tri.triangles) {
      const Point2 centroid = (points[v[0]] + points[v[1]] + points[v[2]]) / 3;
      for (size_t d = 0; d < points.size(); ++d) {
        if (incircle_exact(points[v[0]], points[v[1]], points[v[2]], points[d]) <= 0) continue;
        bool hidden = false;
        for (const Segment& s : segments)
          hidden = hidden || segments_cross(centroid, points[d], points[s[0]], points[s[1]]);
        ASSERT_TRUE(hidden) << "seed " << seed << ": point " << d << " sees into a circumcircle";
      }
    }
  }
}

TEST(ConstrainedDelaunay, SegmentsOnGridPoints) {
  // Grid points (cocircular, many collinear) with segments in every direction that pass through no grid point.
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const std::vector<Point2> points = grid_points(12, 9, seed);
    const std::vector<Segment> segments = random_segments(points, 25, 0.1 * (1 + seed), seed);
    ASSERT_GE(segments.size(), 10u);
    expect_constrained_delaunay(points, segments, triangulate(points, segments));
  }
}

// What remesh gives it: a square's boundary points joined by segments around a lattice turned by the field's
// angle (at 0° cocircular and collinear points by the thousand, at other angles nearly so once rounded).
TEST(ConstrainedDelaunay, TurnedLatticeInsideASegmentBoundary) {
  for (double degrees : {0.0, 30.0, 45.0, 10.0}) {
    const testing::PointSet set = testing::turned_lattice_in_square(4000, degrees);
    expect_constrained_delaunay(set.points, set.segments, triangulate(set.points, set.segments));
  }
}

TEST(ConstrainedDelaunay, SegmentsThatAreAlreadySidesOrRepeatedOrShareEnds) {
  const std::vector<Point2> points = grid_points(5, 5, 1);
  std::vector<Segment> segments;
  for (Index i = 0; i + 1 < Index(points.size()); ++i)
    if ((points[i] - points[i + 1]).norm() < 0.11 && segments.size() < 6) segments.push_back({i, i + 1});
  ASSERT_FALSE(segments.empty());
  segments.push_back({segments[0][1], segments[0][0]});  // the first again, reversed
  expect_constrained_delaunay(points, segments, triangulate(points, segments));
}

// A long segment across a fan of thin triangles: recovery flips many edges.
TEST(ConstrainedDelaunay, LongSegmentAcrossManyEdges) {
  std::vector<Point2> points;
  for (int i = 0; i < 60; ++i) points.emplace_back(i, (i % 2) ? 0.3 : -0.3);
  points.emplace_back(-1, 0);
  points.emplace_back(60, 0);
  const Index a = Index(points.size() - 2), b = Index(points.size() - 1);
  expect_constrained_delaunay(points, {{a, b}}, triangulate(points, {{a, b}}));
}

// A fine lattice near the origin (spacing 0.001: coordinates with full mantissas) inside a ring of points 1000
// away: the differences between them round in double, so the predicates fall through to the full expansion.
TEST(ConstrainedDelaunay, MixedScales) {
  std::vector<Point2> points;
  for (int j = -10; j <= 10; ++j)
    for (int i = -10; i <= 10; ++i) points.emplace_back(i * 0.001, j * 0.001);
  for (int k = 0; k < 24; ++k) points.emplace_back(1000 * std::cos(k * M_PI / 12), 1000 * std::sin(k * M_PI / 12));
  const std::vector<Segment> segments = random_segments(points, 30, 2000, 5);
  expect_constrained_delaunay(points, {}, triangulate(points));
  expect_constrained_delaunay(points, segments, triangulate(points, segments));
}

// Scaling by a power of two changes no predicate's sign, so the triangulation of a scaled copy is the same one,
// even where the predicates' degree-4 products would overflow (2^400: products of 2^1600) or underflow (2^-400).
TEST(ConstrainedDelaunay, PointsScaledFarOutOfRangeGiveTheSameTriangulation) {
  testing::PointSet set = testing::turned_lattice_in_square(2000, 30);
  const std::vector<Point2> grid = grid_points(9, 7, 4);
  set.points.insert(set.points.end(), grid.begin(), grid.end());  // cocircular points too (0.1 from 0.4 on)
  for (size_t i = set.points.size() - grid.size(); i < set.points.size(); ++i)
    set.points[i] = set.points[i] * 0.5 + Point2(0.26, 0.27);
  const Triangulation reference = triangulate(set.points, set.segments);
  expect_constrained_delaunay(set.points, set.segments, reference);
  for (int exponent : {400, -400, 900, -900}) {
    std::vector<Point2> scaled = set.points;
    for (Point2& p : scaled) p = Point2(std::ldexp(p.x(), exponent), std::ldexp(p.y(), exponent));
    const Triangulation tri = triangulate(scaled, set.segments);
    EXPECT_EQ(tri.triangles, reference.triangles) << "2^" << exponent;
    EXPECT_EQ(tri.neighbor, reference.neighbor) << "2^" << exponent;
    EXPECT_EQ(tri.constrained, reference.constrained) << "2^" << exponent;
  }
}

TEST(ConstrainedDelaunay, Errors) {
  const std::vector<Point2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}};
  Triangulation tri;
  // The diagonal 0-2 passes through the centre, point 4.
  std::vector<Segment> through = {{0, 2}};
  Status status = constrained_delaunay(square, through, nullptr, tri);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("passes through point 4"), std::string::npos) << status.message();
  ASSERT_EQ(status.faults().size(), 1u);
  EXPECT_EQ(status.faults()[0].index, 0);
  // Crossing segments that pass through no point.
  const std::vector<Point2> quad = {{0, 0}, {2, 0}, {2, 1}, {0, 1}, {1, 3}, {1, -2}};
  std::vector<Segment> cross = {{0, 2}, {3, 1}};
  status = constrained_delaunay(quad, cross, nullptr, tri);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("segment 0 (0, 2) and segment 1 (3, 1) cross"), std::string::npos)
      << status.message();
  std::vector<Segment> cross_long = {{4, 5}, {0, 2}};
  status = constrained_delaunay(quad, cross_long, nullptr, tri);
  EXPECT_NE(status.message().find("segment 0 (4, 5) and segment 1 (0, 2) cross"), std::string::npos)
      << status.message();
  // A collinear overlap: 0-2 contains 1.
  const std::vector<Point2> line = {{0, 0}, {1, 0}, {2, 0}, {1, 1}};
  std::vector<Segment> overlap = {{0, 1}, {0, 2}};
  status = constrained_delaunay(line, overlap, nullptr, tri);
  EXPECT_NE(status.message().find("passes through point 1"), std::string::npos) << status.message();
  // Duplicate points, far apart in the input.
  std::vector<Point2> duplicate = random_points(50, 3);
  duplicate.push_back(duplicate[17]);
  status = constrained_delaunay(duplicate, {}, nullptr, tri);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("points 17 and 50 are the same"), std::string::npos) << status.message();
  // Out of range, one point, not finite, all on one line.
  std::vector<Segment> out_of_range = {{0, 1}, {2, 9}};
  status = constrained_delaunay(square, out_of_range, nullptr, tri);
  EXPECT_NE(status.message().find("segment 1 (2, 9) names a point out of range"), std::string::npos);
  std::vector<Segment> loop = {{3, 3}};
  status = constrained_delaunay(square, loop, nullptr, tri);
  EXPECT_NE(status.message().find("segment 0 joins point 3 to itself"), std::string::npos);
  std::vector<Point2> nan = square;
  nan[2].y() = std::nan("");
  status = constrained_delaunay(nan, {}, nullptr, tri);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(status.faults().at(0).index, 2);
  status = constrained_delaunay(std::vector<Point2>{{0, 0}, {1, 1}, {2, 2}, {3, 3}}, {}, nullptr, tri);
  EXPECT_NE(status.message().find("one line"), std::string::npos);
  EXPECT_TRUE(tri.triangles.empty());
}

// A caller that triangulates some of its vertices gets its own vertex numbers in the messages; the faults' indices
// stay the segments'.
TEST(ConstrainedDelaunay, ErrorsNameThePointsByTheCallersNumbers) {
  const std::vector<Point2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}};
  const std::vector<Index> names = {10, 11, 12, 13, 14};
  Triangulation tri;
  Status status = constrained_delaunay(square, std::vector<Segment>{{1, 3}, {0, 2}}, nullptr, tri, names);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  // 1-3 goes in first and passes through the centre, caller's point 14.
  EXPECT_NE(status.message().find("segment 0 (11, 13) passes through point 14 (0.5, 0.5)"), std::string::npos)
      << status.message();
  ASSERT_EQ(status.faults().size(), 1u);
  EXPECT_EQ(status.faults()[0].index, 0);
  const std::vector<Point2> quad = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  status = constrained_delaunay(quad, std::vector<Segment>{{0, 2}, {3, 1}}, nullptr, tri, {{7, 5, 3, 1}});
  EXPECT_NE(status.message().find("segment 0 (7, 3) and segment 1 (1, 5) cross"), std::string::npos)
      << status.message();
  std::vector<Point2> duplicate = quad;
  duplicate.push_back(quad[2]);
  status = constrained_delaunay(duplicate, {}, nullptr, tri, {{7, 5, 3, 1, 9}});
  EXPECT_NE(status.message().find("points 3 and 9 are the same"), std::string::npos) << status.message();
  // One name per point, or none.
  status = constrained_delaunay(quad, {}, nullptr, tri, {{7, 5}});
  EXPECT_EQ(status.code(), StatusCode::kInternal);
}

// Exact predicates on doubles cannot resolve a coordinate far nearer 0 than the largest (their products would
// underflow): such a point is refused by name. At the bound itself they are still exact: a point 2^-150 of the
// largest above the square's lower side 0-1 lies inside (4 triangles, 0-1 a side), the same distance below it is a
// hull vertex (3 triangles, 0-1 no side).
TEST(ConstrainedDelaunay, ACoordinateTooNearZeroIsRefusedByName) {
  auto printed = [](double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", x);
    return std::string(text);
  };
  std::vector<Point2> points = {{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1e-320}};
  Triangulation tri;
  Status status = constrained_delaunay(points, {}, nullptr, tri);
  ASSERT_EQ(status.code(), StatusCode::kInvalidArgument);
  ASSERT_EQ(status.faults().size(), 1u);
  EXPECT_EQ(status.faults()[0].kind, FaultKind::kCoordinateRange);
  EXPECT_EQ(status.faults()[0].index, 4);
  EXPECT_NE(status.message().find("point 4 (1, " + printed(1e-320) + ") has a coordinate " + printed(1e-320)),
            std::string::npos)
      << status.message();
  for (const double side : {1.0, -1.0}) {
    points[4].y() = side * std::ldexp(2.0, -150);  // the largest is 2
    status = constrained_delaunay(points, {}, nullptr, tri);
    ASSERT_TRUE(status.is_ok()) << status.message();
    bool side_01 = false;
    for (const auto& t : tri.triangles)
      for (int k = 0; k < 3; ++k) side_01 = side_01 || (t[k] == 0 && t[(k + 1) % 3] == 1);
    EXPECT_EQ(side_01, side > 0) << side;
    EXPECT_EQ(tri.triangles.size(), side > 0 ? 4u : 3u) << side;
  }
}

// The triangles as sets of corners (each sorted): what two triangulations of the same points share.
std::set<std::array<Index, 3>> corner_sets(const Triangulation& tri) {
  std::set<std::array<Index, 3>> sets;
  for (auto v : tri.triangles) {
    std::sort(v.begin(), v.end());
    sets.insert(v);
  }
  return sets;
}

// Points inserted into the triangulation of the others (insert_points) give their constrained Delaunay
// triangulation: every property expect_constrained_delaunay checks, and, in general position (random doubles, where
// it is unique), the very triangles constrained_delaunay makes of all the points at once (a second method).
TEST(InsertPoints, RandomPointsIntoATriangulationOfTheRestAreTheirTriangulation) {
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    std::vector<Point2> points = random_points(60 + 15 * seed, seed);
    // The first points' hull holds every later one: the box's corners first.
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Point2& p : points)
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    points.insert(points.begin(), {{x0 - 1, y0 - 1}, {x1 + 1, y0 - 1}, {x1 + 1, y1 + 1}, {x0 - 1, y1 + 1}});
    const size_t first = points.size() / 2;
    const std::vector<Point2> before(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(first));
    const std::vector<Segment> segments = random_segments(before, 6 + seed, seed % 2 ? 3.0 : 0.6, seed + 7);
    ASSERT_GE(segments.size(), 3u);
    // Later points on a segment's line within its span would lie on it: none, in general position.
    Triangulation tri = triangulate(before, segments);
    const Status status = insert_points(points, first, nullptr, tri);
    ASSERT_TRUE(status.is_ok()) << status.message();
    expect_constrained_delaunay(points, segments, tri);
    EXPECT_EQ(corner_sets(tri), corner_sets(triangulate(points, segments))) << "seed " << seed;
  }
}

// Cocircular and collinear everywhere: a lattice inside a boundary of segments (what remesh triangulates), then
// points at cell centres (inside a triangle) and at the middles of cell sides and of cell diagonals (on a side of a
// triangle, or on the side between two: the split in four), none on a segment.
TEST(InsertPoints, PointsAtLatticeCentresAndOnSidesKeepItConstrainedDelaunay) {
  for (double degrees : {0.0, 30.0}) {
    testing::PointSet set = testing::turned_lattice_in_square(600, degrees);
    const size_t first = set.points.size();
    std::mt19937 rng(3);
    Triangulation tri = triangulate(set.points, set.segments);
    std::vector<Point2> added;
    std::set<std::pair<double, double>> taken;
    for (const Point2& p : set.points) taken.insert({p.x(), p.y()});
    for (size_t t = 0; t < tri.triangles.size() && added.size() < 60; t += 1 + rng() % 7) {
      const auto& v = tri.triangles[t];
      const int k = static_cast<int>(rng() % 4);  // 3: the centroid; else the middle of side k
      if (k < 3 && tri.constrained[t][k]) continue;
      const Point2 p = k == 3 ? Point2((set.points[v[0]] + set.points[v[1]] + set.points[v[2]]) / 3)
                              : Point2(0.5 * (set.points[v[k]] + set.points[v[(k + 1) % 3]]));
      if (taken.insert({p.x(), p.y()}).second) added.push_back(p);
    }
    ASSERT_GE(added.size(), 40u);
    set.points.insert(set.points.end(), added.begin(), added.end());
    const Status status = insert_points(set.points, first, nullptr, tri);
    ASSERT_TRUE(status.is_ok()) << status.message();
    expect_constrained_delaunay(set.points, set.segments, tri);
  }
}

TEST(InsertPoints, APointOnASegmentOutsideOrRepeatedIsRefusedByIndex) {
  const std::vector<Point2> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1.2}};
  const std::vector<Segment> sides = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}};
  const std::pair<Point2, std::string> cases[] = {{{1, 1}, "point 5 (1, 1) lies on a segment"},
                                                  {{1, 0}, "point 5 (1, 0) lies on a segment"},
                                                  {{3, 1}, "point 5 (3, 1) lies outside the triangulation"},
                                                  {{1, 1.2}, "points 4 and 5 are the same point 5 (1, 1.2)"}};
  for (const auto& [point, message] : cases) {
    Triangulation tri = triangulate(square, sides);
    std::vector<Point2> points = square;
    points.push_back(point);
    const Status status = insert_points(points, square.size(), nullptr, tri);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << message;
    EXPECT_EQ(status.message(), message);
    EXPECT_TRUE(tri.triangles.empty());
  }
}

// remesh's choice: the points inserted where insert_points takes them all, else every point triangulated again. A
// point outside the triangulation (refused by insert_points, checked here) leaves the constrained Delaunay
// triangulation of all the points with every segment; points it takes leave insert_points' very triangles (not a
// second triangulation's, which on a lattice's cocircular points may differ); a point on a segment, which
// constrained_delaunay refuses too, its fault.
TEST(InsertOrTriangulate, APointInsertionRefusesIsTriangulatedWithAllTheOthers) {
  testing::PointSet set = testing::turned_lattice_in_square(400, 30);
  const size_t first = set.points.size();
  const Triangulation before = triangulate(set.points, set.segments);
  double x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Point2& p : set.points) x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  std::vector<Point2> inside;  // cell centres, inside a triangle each
  for (size_t t = 0; t < before.triangles.size() && inside.size() < 30; t += 11) {
    const auto& v = before.triangles[t];
    inside.push_back((set.points[v[0]] + set.points[v[1]] + set.points[v[2]]) / 3);
  }
  std::vector<Point2> taken = set.points;
  taken.insert(taken.end(), inside.begin(), inside.end());
  Triangulation inserted = before;
  ASSERT_TRUE(insert_points(taken, first, nullptr, inserted).is_ok());
  Triangulation tri = before;
  ASSERT_TRUE(insert_or_triangulate(taken, first, set.segments, nullptr, tri).is_ok());
  expect_constrained_delaunay(taken, set.segments, tri);
  EXPECT_EQ(tri.triangles, inserted.triangles);

  std::vector<Point2> refused = taken;
  refused.insert(refused.begin() + static_cast<std::ptrdiff_t>(first) + 10, Point2(x1 + 1, 0.5 * (y0 + y1)));
  Triangulation alone = before;
  const Status insertion = insert_points(refused, first, nullptr, alone);
  ASSERT_EQ(insertion.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(insertion.message().find("lies outside the triangulation"), std::string::npos) << insertion.message();
  tri = before;
  const Status status = insert_or_triangulate(refused, first, set.segments, nullptr, tri);
  ASSERT_TRUE(status.is_ok()) << status.message();
  expect_constrained_delaunay(refused, set.segments, tri);

  std::vector<Point2> on_segment = taken;
  const Segment& s = set.segments[0];
  on_segment.push_back(0.5 * (set.points[s[0]] + set.points[s[1]]));
  tri = before;
  const Status fault = insert_or_triangulate(on_segment, first, set.segments, nullptr, tri);
  EXPECT_EQ(fault.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(fault.message().find("passes through point " + std::to_string(on_segment.size() - 1)), std::string::npos)
      << fault.message();
}

TEST(ConstrainedDelaunay, Cancelled) {
  const std::vector<Point2> points = random_points(3 * RunControl::kPollInterval, 9);
  RunControl control;
  int polls = 0;
  control.cancelled = [&] { return ++polls >= 2; };
  Triangulation tri;
  const Status status = constrained_delaunay(points, {}, &control, tri);
  EXPECT_EQ(status.code(), StatusCode::kCancelled);
  EXPECT_EQ(polls, 2);
  EXPECT_TRUE(tri.triangles.empty());
}

}  // namespace
}  // namespace quadify::detail
