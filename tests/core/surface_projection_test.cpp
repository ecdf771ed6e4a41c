#include "quadify/surface_projection.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace quadify {
namespace {

// The nearest of many points of the triangle (a barycentric grid, edges included): an independent reference.
double brute_force_distance(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  constexpr int kSteps = 400;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; i + j <= kSteps; ++j) {
      const double u = double(i) / kSteps, v = double(j) / kSteps;
      best = std::min(best, (a + u * (b - a) + v * (c - a) - p).norm());
    }
  return best;
}

TEST(ClosestPointOnTriangle, IsOnTheTriangleAndNoFartherThanAnyOfItsPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  auto random_point = [&] { return Point3(coordinate(rng), coordinate(rng), coordinate(rng)); };
  for (int trial = 0; trial < 200; ++trial) {
    const Point3 a = random_point(), b = random_point(), c = random_point(), p = 2 * random_point();
    const Point3 q = closest_point_on_triangle(p, a, b, c);
    // On the triangle: in its plane, with barycentric coordinates in [0, 1].
    const Point3 n = (b - a).cross(c - a);
    EXPECT_NEAR((q - a).dot(n.normalized()), 0.0, 1e-12);
    const double area = n.norm();
    const double wa = (b - q).cross(c - q).dot(n) / (area * area), wb = (c - q).cross(a - q).dot(n) / (area * area);
    EXPECT_GE(wa, -1e-9);
    EXPECT_GE(wb, -1e-9);
    EXPECT_GE(1 - wa - wb, -1e-9);
    // Nearest: the grid's best is at most one grid step (the longest side / 400) farther, never nearer.
    const double reference = brute_force_distance(p, a, b, c);
    EXPECT_LE((q - p).norm(), reference + 1e-12) << "trial " << trial;
    const double step = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}) / 400;
    EXPECT_GE((q - p).norm(), reference - step) << "trial " << trial;
  }
}

TEST(ClosestPointOnTriangle, CornersEdgesAndFaceByHand) {
  const Point3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_EQ(closest_point_on_triangle(Point3(-1, -1, 5), a, b, c), a);
  EXPECT_EQ(closest_point_on_triangle(Point3(3, -1, 0), a, b, c), b);
  EXPECT_TRUE(closest_point_on_triangle(Point3(1, -3, 1), a, b, c).isApprox(Point3(1, 0, 0)));
  EXPECT_TRUE(closest_point_on_triangle(Point3(2, 2, 0), a, b, c).isApprox(Point3(1, 1, 0)));  // the hypotenuse
  EXPECT_TRUE(closest_point_on_triangle(Point3(0.5, 0.5, -4), a, b, c).isApprox(Point3(0.5, 0.5, 0)));
}

}  // namespace
}  // namespace quadify
