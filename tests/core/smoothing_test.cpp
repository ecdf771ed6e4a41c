#include "quadify/smoothing.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fixtures.hpp"
#include "quadify/quality.hpp"

namespace quadify {
namespace {

double min_quality(const QuadMesh& mesh) {
  double worst = 1e300;
  for (const auto& q : mesh.quads) worst = std::min(worst, scaled_jacobian(corners(mesh.vertices, q)));
  return worst;
}

TEST(Smoothing, OneInteriorNodeMovesToTheCentreOfItsNeighbours) {
  QuadMesh mesh = testing::structured_quads(2, 2);  // node 4 is the only interior node
  mesh.vertices[4] = Point3(1.3, 0.8, 0);
  const QuadMesh before = mesh;
  ASSERT_TRUE(smooth(mesh, 1, SmoothingMethod::kLaplacian));
  EXPECT_NEAR((mesh.vertices[4] - Point3(1, 1, 0)).norm(), 0.0, 1e-15);  // mean of (1,0) (0,1) (2,1) (1,2)
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    if (v != 4) {
      EXPECT_EQ(mesh.vertices[v], before.vertices[v]);
    }
}

TEST(Smoothing, LaplacianRestoresAPerturbedStructuredGrid) {
  QuadMesh mesh = testing::structured_quads(6, 6);
  std::mt19937 rng(7);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const int i = static_cast<int>(v % 7), j = static_cast<int>(v / 7);
    if (i > 0 && i < 6 && j > 0 && j < 6) mesh.vertices[v] += Point3((rng() % 100) / 400.0, (rng() % 100) / 400.0, 0);
  }
  ASSERT_TRUE(smooth(mesh, 400, SmoothingMethod::kLaplacian));
  // The regular grid is the discrete harmonic map with these boundary values: the fixed point.
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    EXPECT_NEAR((mesh.vertices[v] - Point3(v % 7, v / 7, 0)).norm(), 0.0, 1e-9) << v;
}

TEST(Smoothing, GuardedNeverLowersTheWorstElement) {
  QuadMesh mesh = testing::structured_quads(8, 8);
  std::mt19937 rng(11);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const int i = static_cast<int>(v % 9), j = static_cast<int>(v / 9);
    if (i > 0 && i < 8 && j > 0 && j < 8)
      mesh.vertices[v] += Point3((rng() % 100) / 250.0 - 0.2, (rng() % 100) / 250.0 - 0.2, 0);
  }
  const double before = min_quality(mesh);
  ASSERT_GT(before, 0.0);
  ASSERT_TRUE(smooth(mesh, 20, SmoothingMethod::kGuarded));
  EXPECT_GE(min_quality(mesh), before);
}

TEST(Smoothing, CancelledSmoothingStops) {
  QuadMesh mesh = testing::structured_quads(3, 3);
  RunControl control;
  control.cancelled = [] { return true; };
  EXPECT_FALSE(smooth(mesh, 10, SmoothingMethod::kLaplacian, control));
}

}  // namespace
}  // namespace quadify
