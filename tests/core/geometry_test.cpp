#include "quadify/geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace quadify {
namespace {

using Point2 = Point2;

// A rigid rotation of space (about the axis (1, 2, 3) by 0.7 rad) and a shift: no axis stays where it was.
Point3 moved(const Point2& p) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Point3(1, 2, 3).normalized()).toRotationMatrix();
  return R * Point3(p.x(), p.y(), 0) + Point3(5, -2, 7);
}

TEST(Geometry, LengthFastIsHypotToAnUlpAndKeepsHypotsRange) {
  // Where the squares are normal doubles: sqrt of the squared length, within an ulp or so of hypot.
  for (const Point2& v : {Point2(3, 4), Point2(1e-3, -2e-4), Point2(-1e100, 3e99), Point2(0.6, 0), Point2(1e-150, 1)})
    EXPECT_NEAR(length_fast(v), std::hypot(v.x(), v.y()), 4e-16 * std::hypot(v.x(), v.y())) << v.transpose();
  // Where they overflow or underflow, hypot itself: sqrt of the squares would give infinity or zero.
  for (const Point2& v : {Point2(1e200, -1e200), Point2(3e-200, 4e-200), Point2(1e-160, 0)})
    EXPECT_EQ(length_fast(v), std::hypot(v.x(), v.y())) << v.transpose();
  EXPECT_EQ(length_fast(Point2(0, 0)), 0.0);
}

TEST(Geometry, CircumradiusOfEquilateralTriangleIsSideOverRootThree) {
  EXPECT_NEAR(circumradius(Point2(0, 0), Point2(1, 0), Point2(0.5, std::sqrt(3.0) / 2)), 1 / std::sqrt(3.0), 1e-15);
  EXPECT_TRUE(std::isinf(circumradius(Point2(0, 0), Point2(1, 0), Point2(2, 0))));
}

TEST(Geometry, TangentCircleOfThreeSidesOfASquareHasHalfTheSide) {
  // Lines y = 0, x = 1 and y = 1: the circle between the parallel lines has radius 1/2.
  EXPECT_NEAR(tangent_circle_radius(Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)), 0.5, 1e-15);
  // Three collinear-parallel lines have no such circle.
  EXPECT_TRUE(std::isnan(tangent_circle_radius(Point2(0, 0), Point2(1, 0), Point2(2, 0), Point2(3, 0))));
}

TEST(QuadCentroid, AreaCentroidOfATrapezoid) {
  // Trapezoid with parallel sides 4 (y = 0) and 2 (y = 1): centroid height h(b + 2a)/(3(a + b)) = 4/9.
  const Point2 c = quad_centroid({Point2(0, 0), Point2(4, 0), Point2(3, 1), Point2(1, 1)});
  EXPECT_NEAR(c.x(), 2.0, 1e-14);
  EXPECT_NEAR(c.y(), 1.0 * (4 + 2 * 2) / (3.0 * 6), 1e-14);
}

TEST(Geometry, CrossIsTheZComponentInThePlaneAndTheVectorInSpace) {
  EXPECT_EQ(cross(Point2(2, 0), Point2(0, 3)), 6.0);
  EXPECT_EQ(cross(Point2(0, 3), Point2(2, 0)), -6.0);
  const Point3 c = cross(Point3(2, 0, 0), Point3(0, 3, 0));
  EXPECT_EQ(c, Point3(0, 0, 6));
  // An expression as argument (b − a), as the callers write it.
  EXPECT_EQ(cross(Point2(3, 1) - Point2(1, 1), Point2(1, 4) - Point2(1, 1)), 6.0);
  EXPECT_EQ(cross_norm(Point2(0, 3), Point2(2, 0)), 6.0);
  EXPECT_EQ(cross_norm(Point3(0, 3, 0), Point3(2, 0, 0)), 6.0);
}

TEST(Geometry, TurnLeftInThePlaneIsTheNormalCrossInSpace) {
  const Point2 u(0.6, 0.8);
  const Point2 l = turn_left(u);
  const Point3 l3 = turn_left(Point3(0.6, 0.8, 0), Point3(0, 0, 1));
  EXPECT_EQ(l3, Point3(l.x(), l.y(), 0));
  EXPECT_EQ(l.dot(u), 0.0);
  EXPECT_GT(cross(u, l), 0.0);  // to the left: counter-clockwise
}

TEST(Geometry, OrientationAndSignedSineFollowTheTurn) {
  EXPECT_EQ(orientation(Point2(0, 0), Point2(1, 0), Point2(0, 1)), 1);
  EXPECT_EQ(orientation(Point2(0, 0), Point2(0, 1), Point2(1, 0)), -1);
  EXPECT_EQ(orientation(Point2(0, 0), Point2(1, 1), Point2(2, 2)), 0);
  EXPECT_NEAR(signed_sine(Point2(1, 0), Point2(1, 1)), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(signed_sine(Point2(1, 1), Point2(1, 0)), -std::sqrt(0.5), 1e-15);
  EXPECT_EQ(signed_sine(Point2(0, 0), Point2(1, 0)), 0.0);
  EXPECT_NEAR(triangle_signed_area(Point2(0, 0), Point2(2, 0), Point2(0, 3)), 3.0, 1e-15);
}

TEST(Geometry, CotangentOfKnownAngles) {
  EXPECT_NEAR(cotangent(Point2(0, 0), Point2(1, 0), Point2(1, 1)), 1.0, 1e-15);  // 45°
  EXPECT_NEAR(cotangent(Point2(0, 0), Point2(1, 0), Point2(0, 2)), 0.0, 1e-15);  // 90°
  EXPECT_NEAR(cotangent(Point2(0, 0), Point2(1, 0), Point2(0.5, std::sqrt(3.0) / 2)), 1 / std::sqrt(3.0), 1e-15);
  EXPECT_EQ(cotangent(Point2(0, 0), Point2(1, 0), Point2(2, 0)), 0.0);  // parallel sides
}

TEST(Geometry, DimensionGenericMeasuresDoNotChangeUnderARigidMotionIntoSpace) {
  const Point2 a(0.3, -0.1), b(2.1, 0.4), c(0.9, 1.7);
  EXPECT_NEAR(circumradius(moved(a), moved(b), moved(c)), circumradius(a, b, c), 1e-13);
  EXPECT_NEAR(cotangent(moved(a), moved(b), moved(c)), cotangent(a, b, c), 1e-13);
  EXPECT_NEAR(cross_norm(moved(b) - moved(a), moved(c) - moved(a)), std::abs(cross(b - a, c - a)), 1e-13);
  const Point2 p(1.5, 1.9);
  const auto [d2, t] = segment_distance2(p, b, c);
  const auto [d2_3, t_3] = segment_distance2(moved(p), moved(b), moved(c));
  EXPECT_NEAR(d2_3, d2, 1e-13);
  EXPECT_NEAR(t_3, t, 1e-13);
}

TEST(Geometry, SegmentDistanceClampsToTheEnds) {
  const auto [d2, t] = segment_distance2(Point2(3, 1), Point2(0, 0), Point2(2, 0));
  EXPECT_NEAR(d2, 2.0, 1e-15);
  EXPECT_EQ(t, 1.0);
  const auto [d2_mid, t_mid] = segment_distance2(Point2(0.5, 2), Point2(0, 0), Point2(2, 0));
  EXPECT_NEAR(d2_mid, 4.0, 1e-15);
  EXPECT_NEAR(t_mid, 0.25, 1e-15);
}

TEST(Geometry, BarycentricCoordinatesRebuildThePoint) {
  const Point2 a(0.3, -0.1), b(2.1, 0.4), c(0.9, 1.7), p(1.0, 0.6);
  const auto l = barycentric(p, a, b, c, cross(b - a, c - a));
  EXPECT_NEAR(l[0] + l[1] + l[2], 1.0, 1e-15);
  const Point2 back = l[0] * a + l[1] * b + l[2] * c;
  EXPECT_NEAR((back - p).norm(), 0.0, 1e-14);
  const auto flipped = barycentric(p, a, c, b, cross(c - a, b - a));  // either orientation
  EXPECT_NEAR(flipped[1], l[2], 1e-15);
}

TEST(Geometry, StrictConvexityAndCorners) {
  const std::vector<Point2> V{Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1), Point2(0.5, 0.2)};
  EXPECT_TRUE(is_strictly_convex(corners(V, std::array<uint32_t, 4>{0, 1, 2, 3})));
  EXPECT_FALSE(is_strictly_convex(corners(V, std::array<uint32_t, 4>{0, 1, 4, 3})));  // reflex at 4
  EXPECT_FALSE(is_strictly_convex(corners(V, std::array<uint32_t, 4>{0, 3, 2, 1})));  // clockwise
}

TEST(Geometry, BoundingBoxOfPoints) {
  BoundingBox<Point3> box;
  box.add(Point3(1, -2, 3));
  box.add(Point3(-1, 5, 0));
  EXPECT_EQ(box.lo, Point3(-1, -2, 0));
  EXPECT_EQ(box.hi, Point3(1, 5, 3));
  EXPECT_EQ(box.size(), Point3(2, 7, 3));
}

}  // namespace
}  // namespace quadify
