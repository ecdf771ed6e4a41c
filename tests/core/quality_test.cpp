#include "quadify/quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "angles.hpp"
#include "quadify/surface.hpp"

namespace quadify {
namespace {

const double kSqrt2 = std::sqrt(2.0);

Quad unit_square() { return {Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)}; }

TEST(GeometricIrregularity, SquareScoresZero) {
  // R = √2/2 (half the diagonal), r = 1/2, so r/R = 1/√2 and e_g = 1 − √2/√2 = 0.
  EXPECT_NEAR(geometric_irregularity(unit_square()), 0.0, 1e-15);
}

TEST(GeometricIrregularity, TwoByOneRectangle) {
  // R is half the diagonal: √5/2. The runs (bottom, right, top) and (top, left, bottom) fit the circle
  // between the long sides, r = 1/2; the other two runs give r = 1. So r/R = 1/√5, e_g = 1 − √2/√5.
  const Quad q{Point2(0, 0), Point2(2, 0), Point2(2, 1), Point2(0, 1)};
  EXPECT_NEAR(geometric_irregularity(q), 1 - kSqrt2 / std::sqrt(5.0), 1e-14);
}

TEST(GeometricIrregularity, Kite) {
  // Kite A(0,−1) B(1,0) C(0,2) D(−1,0). A kite has an incircle, which is the tangent circle of every run:
  // r = area / semiperimeter = 3 / (√2 + √5). Circumradii: DAB → 1 (centre 0), BCD → 1.25 (centre (0, 0.75)),
  // ABC and CDA → √2.5 (centre (∓0.5, 0.5)). So e_g = 1 − √2 · r / √2.5.
  const Quad q{Point2(0, -1), Point2(1, 0), Point2(0, 2), Point2(-1, 0)};
  const double r = 3 / (kSqrt2 + std::sqrt(5.0));
  EXPECT_NEAR(geometric_irregularity(q), 1 - kSqrt2 * r / std::sqrt(2.5), 1e-14);
}

TEST(GeometricIrregularity, NonConvexAndDegenerateQuadsScoreOne) {
  const Quad dart{Point2(0, 0), Point2(2, 1), Point2(0, 2), Point2(0.5, 1)};  // reflex corner at (0.5, 1)
  EXPECT_FALSE(is_strictly_convex(dart));
  EXPECT_EQ(geometric_irregularity(dart), 1.0);
  const Quad flat{Point2(0, 0), Point2(1, 0), Point2(2, 0), Point2(1, 1)};  // three collinear corners
  EXPECT_FALSE(is_strictly_convex(flat));
  EXPECT_EQ(geometric_irregularity(flat), 1.0);
  const Quad clockwise{Point2(0, 0), Point2(0, 1), Point2(1, 1), Point2(1, 0)};
  EXPECT_EQ(geometric_irregularity(clockwise), 1.0);
}

TEST(DirectionalityError, SquareAgainstUniformFields) {
  EXPECT_NEAR(directionality_error(unit_square(), at_degrees(0)), 0.0, 1e-15);
  EXPECT_NEAR(directionality_error(unit_square(), at_degrees(90)), 0.0, 1e-15);
  // At 45° each edge gives max(|cos 45°|, |sin 45°|) = 1/√2: (2 + √2)(1 − 1/√2) = 1.
  EXPECT_NEAR(directionality_error(unit_square(), at_degrees(45)), 1.0, 1e-15);
  // At 30°: each edge gives cos 30° = √3/2.
  EXPECT_NEAR(directionality_error(unit_square(), at_degrees(30)), (2 + kSqrt2) * (1 - std::sqrt(3.0) / 2), 1e-14);
  EXPECT_EQ(directionality_error(unit_square(), Point2::Zero()), 0.0);
}

TEST(DirectionalityError, ParallelogramHalfAligned) {
  // Edges (1,0) and (1,1) against 45°: 1/√2 for the horizontal pair and 1 for the diagonal pair, so
  // e_d = (2 + √2)(1 − (1 + 1/√2)/2) = 1/2.
  const Quad q{Point2(0, 0), Point2(1, 0), Point2(2, 1), Point2(1, 1)};
  EXPECT_NEAR(directionality_error(q, at_degrees(45)), 0.5, 1e-14);
}

TEST(ScaledJacobian, RectangleParallelogramAndInvertedQuad) {
  EXPECT_NEAR(scaled_jacobian({Point2(0, 0), Point2(3, 0), Point2(3, 1), Point2(0, 1)}), 1.0, 1e-15);
  // Corner angles 60° and 120°: sin = √3/2 at every corner.
  const Point2 s(0.5, std::sqrt(3.0) / 2);
  EXPECT_NEAR(scaled_jacobian({Point2(0, 0), Point2(1, 0), Point2(1, 0) + s, s}), std::sqrt(3.0) / 2, 1e-15);
  EXPECT_LT(scaled_jacobian({Point2(0, 0), Point2(2, 1), Point2(0, 2), Point2(1.5, 1)}), 0.0);  // reflex corner
  EXPECT_NEAR(triangle_scaled_jacobian(Point2(0, 0), Point2(1, 0), Point2(0.5, std::sqrt(3.0) / 2)), 1.0, 1e-15);
  EXPECT_LT(triangle_scaled_jacobian(Point2(0, 0), Point2(0, 1), Point2(1, 0)), 0.0);
}

// warp_deg skips the four normals for a quad at one z whose split triangles all turn one way (quality.cpp): the
// same bits as the long way (the angle between each split's two triangle normals), on random quads at one z
// (convex, reflex, bow ties, repeated and collinear corners, tiny and huge coordinates) and off it.
TEST(WarpDeg, AQuadAtOneZGivesWhatItsSplitsNormalsGiveBitForBit) {
  const auto long_way = [](const std::array<Point3, 4>& q) {
    double worst = 0;
    for (int k = 0; k < 2; ++k) {
      const Point3 &a = q[k], &b = q[k + 1], &c = q[k + 2], &d = q[(k + 3) % 4];
      worst = std::max(worst, angle_between_deg(triangle_normal(a, b, c), triangle_normal(a, c, d)));
    }
    return worst;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> small(-2, 2);
  size_t zero = 0, folded = 0;
  for (int i = 0; i < 50000; ++i) {
    const double scale = std::array<double, 5>{1.0, 1e-155, 1e-100, 1e100, 1e155}[i % 5];
    const double z = i % 7 == 0 ? 0.0 : 3.5;
    std::array<Point3, 4> q;
    for (Point3& p : q) {  // lattice points now and then: collinear and repeated corners
      p = i % 3 == 0 ? Point3(small(rng), small(rng), z) : Point3(unit(rng), unit(rng), z);
      p.head<2>() *= scale;
    }
    if (i % 11 == 0) q[2].z() += 1e-3 * scale;  // off the plane: the long way, always
    const double expected = long_way(q), got = warp_deg(q);
    ASSERT_EQ(std::bit_cast<uint64_t>(got), std::bit_cast<uint64_t>(expected))
        << i << ": " << got << " against " << expected;
    zero += got == 0;
    folded += got == 180;
  }
  EXPECT_GT(zero, 10000u);  // both kinds were met
  EXPECT_GT(folded, 1000u);
}

// WarpMaximum skips warp_deg for quads that cannot raise the maximum: it must give the largest finite warp_deg bit
// for bit. Quads off the plane with warps from 0 to 180° (random, in rising and in falling order, so that the
// maximum is raised often or set early), near-ties (the worst quad again with each coordinate a few ulps off, whose
// warp_deg differs from it in the last bits: a bar without a margin would skip one that is larger), degenerate
// splits, tiny and huge coordinates, and NaN corners (left out, as the metrics leave them).
TEST(WarpMaximum, GivesTheLargestFiniteWarpBitForBit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> ulps(-4, 4);
  auto random_quad = [&](double lift, double scale) {
    std::array<Point3, 4> q = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0)};
    for (Point3& p : q) p = (p + 0.3 * Point3(unit(rng), unit(rng), lift * unit(rng))) * scale;
    return q;
  };
  auto nudged = [&](std::array<Point3, 4> q) {
    for (Point3& p : q)
      for (int k = 0; k < 3; ++k) {
        auto bits = std::bit_cast<int64_t>(p[k]);
        p[k] = std::bit_cast<double>(bits + ulps(rng));
      }
    return q;
  };
  size_t differing_ties = 0;  // near-ties whose warp differs from the maximum: the case a margin is for
  for (int trial = 0; trial < 60; ++trial) {
    const double scale = std::array<double, 4>{1.0, 1e-120, 1e120, 3e-145}[trial % 4];
    std::vector<std::array<Point3, 4>> quads;
    for (int i = 0; i < 2000; ++i) quads.push_back(random_quad(trial % 5 == 0 ? 4.0 : 0.02 * (trial % 7), scale));
    const auto by_warp = [](const auto& x, const auto& y) { return warp_deg(x) < warp_deg(y); };
    if (trial % 3 == 1) std::sort(quads.begin(), quads.end(), by_warp);
    if (trial % 3 == 2) std::sort(quads.rbegin(), quads.rend(), by_warp);
    const auto worst = *std::max_element(quads.begin(), quads.end(), by_warp);
    for (int i = 0; i < 200; ++i) quads.push_back(nudged(worst));
    quads.push_back({worst[0], worst[0], worst[2], worst[3]});  // a repeated corner: a degenerate split
    if (trial % 10 == 0) quads.push_back({worst[0], worst[1], Point3(NAN, 0, 0), worst[3]});
    WarpMaximum warp, given_splits;  // the second told each quad's splits, as the metrics tell it
    double expected = 0;
    for (const auto& q : quads) {
      warp.add(q);
      given_splits.add(q, quad_splits(q));
      const double w = warp_deg(q);
      if (std::isfinite(w)) expected = std::max(expected, w);
    }
    for (size_t i = quads.size() - 202; i < quads.size() - 2; ++i)
      differing_ties += warp_deg(quads[i]) != warp_deg(worst);
    ASSERT_EQ(std::bit_cast<uint64_t>(warp.value()), std::bit_cast<uint64_t>(expected))
        << "trial " << trial << ": " << warp.value() << " against " << expected;
    ASSERT_EQ(std::bit_cast<uint64_t>(given_splits.value()), std::bit_cast<uint64_t>(expected)) << "trial " << trial;
  }
  EXPECT_GT(differing_ties, 1000u);  // near-ties were met
}

// warp_exceeds as it was written: each split's cosine against the bar with the square root of the squared lengths.
bool warp_exceeds_by_roots(const std::array<Point3, 4>& q, double cos_max_warp) {
  for (int k = 0; k < 2; ++k) {
    const Point3 &a = q[k], &b = q[k + 1], &c = q[k + 2], &d = q[(k + 3) % 4];
    const Point3 u = (b - a).cross(c - a), v = (c - a).cross(d - a);
    const double lengths = std::sqrt(u.squaredNorm() * v.squaredNorm());
    if (lengths > 0 && u.dot(v) < cos_max_warp * lengths) return true;
  }
  return false;
}

// warp_exceeds compares squares where they decide and takes the root only near the bar: it must decide every quad as
// the root does. Random quads of every warp at five scales (squared lengths near under- and overflow too), bars of
// both signs, tiny, large and NaN, and bars at each quad's own split cosine a few ulps either way, where the squares
// alone (without a margin) decide some quads the other way.
TEST(WarpExceeds, DecidesEveryQuadAsTheSquareRootDoes) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> ulps(-4, 4);
  size_t exceeding = 0, not_exceeding = 0, at_the_bar = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const double scale = std::array<double, 5>{1.0, 1e-120, 1e120, 3e-145, 1e-75}[trial % 5];
    const double lift = std::array<double, 4>{0.01, 0.3, 2.0, 0.0}[trial % 4];
    std::array<Point3, 4> q = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0)};
    for (Point3& p : q) p = (p + 0.4 * Point3(unit(rng), unit(rng), lift * unit(rng))) * scale;
    if (trial % 97 == 0) q[2] = q[1];  // a degenerate split
    double bar = std::array<double, 10>{
        std::cos(M_PI / 6), unit(rng), 0.0, 1e-11, -1e-11, 1e-10, -0.5, -2.0, 1.0, 4.5}[trial % 10];
    if (trial % 3 == 0) {  // the quad's own cosine of one split, nudged
      const int k = trial % 2;
      const Point3 &a = q[k], &b = q[k + 1], &c = q[k + 2], &d = q[(k + 3) % 4];
      const Point3 u = (b - a).cross(c - a), v = (c - a).cross(d - a);
      const double cosine = u.dot(v) / std::sqrt(u.squaredNorm() * v.squaredNorm());
      if (std::isfinite(cosine)) {
        bar = std::bit_cast<double>(std::bit_cast<int64_t>(cosine) + ulps(rng));
        ++at_the_bar;
      }
    }
    if (trial % 1001 == 0) bar = std::nan("");
    const bool expected = warp_exceeds_by_roots(q, bar);
    ASSERT_EQ(warp_exceeds(q, bar), expected) << "trial " << trial << ", bar " << bar;
    ASSERT_EQ(warp_exceeds(quad_splits(q), bar), expected) << "trial " << trial;
    (expected ? exceeding : not_exceeding) += 1;
  }
  EXPECT_GT(exceeding, 10000u);  // both answers, and many bars at a quad's own cosine, were met
  EXPECT_GT(not_exceeding, 20000u);
  EXPECT_GT(at_the_bar, 10000u);
}

}  // namespace
}  // namespace quadify
