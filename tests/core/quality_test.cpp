#include "quadify/quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "quadify/surface.hpp"

namespace quadify {
namespace {

const double kSqrt2 = std::sqrt(2.0);

Quad unit_square() { return {Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)}; }

Point2 at_degrees(double deg) {
  const double r = deg * M_PI / 180;
  return {std::cos(r), std::sin(r)};
}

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

}  // namespace
}  // namespace quadify
