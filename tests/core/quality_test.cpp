#include "quadify/quality.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace quadify
