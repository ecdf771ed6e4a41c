#include "quadify/metrics.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "fixtures.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/quality.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"

namespace quadify {
namespace {

TEST(Metrics, StructuredQuadGrid) {
  const int m = 5;
  const Metrics metrics = compute_metrics(testing::structured_quads(m, m), testing::uniform_field(0));
  EXPECT_EQ(metrics.quads, 25u);
  EXPECT_EQ(metrics.triangles, 0u);
  EXPECT_NEAR(metrics.mean_e_g, 0.0, 1e-15);
  EXPECT_NEAR(metrics.mean_e_d, 0.0, 1e-15);
  EXPECT_NEAR(metrics.max_e_g, 0.0, 1e-15);
  EXPECT_NEAR(metrics.min_scaled_jacobian, 1.0, 1e-15);
  EXPECT_EQ(metrics.inverted_elements, 0u);
  // Eq. 12 on an m × m grid: corners have 2 neighbours (D = 2), the 4(m − 1) other boundary nodes have 3
  // (|3 − 2| = 1), interior nodes have 4: e_t = 4(m − 1)/(m + 1)². Over interior nodes only: 0.
  EXPECT_NEAR(metrics.e_t, 4.0 * (m - 1) / ((m + 1) * (m + 1)), 1e-15);
  EXPECT_NEAR(metrics.e_t_interior, 0.0, 1e-15);
}

TEST(Metrics, FortyFiveDegreeFieldOnSquaresAndAMixedMesh) {
  QuadMesh mesh = testing::structured_quads(2, 1);
  mesh.vertices.push_back(Point3(3, 0.5, 0));
  mesh.triangles.push_back({2, 6, 5});  // a triangle to the right of the two squares
  const Metrics metrics = compute_metrics(mesh, testing::uniform_field(45));
  EXPECT_EQ(metrics.quads, 2u);
  EXPECT_EQ(metrics.triangles, 1u);
  EXPECT_NEAR(metrics.mean_e_d, 1.0, 1e-14);  // e_d of a square at 45° is 1 (quality_test)
  // Node degrees: 0 → 2, 1 → 3, 2 → 3 (1, 5, 6), 3 → 2, 4 → 3, 5 → 3 (2, 4, 6), 6 → 2; all on the boundary:
  // Σ|dv − 2| = 0 + 1 + 1 + 0 + 1 + 1 + 0 = 4 over 7 nodes.
  EXPECT_NEAR(metrics.e_t, 4.0 / 7, 1e-15);
  EXPECT_EQ(metrics.e_t_interior, 0.0);
}

TEST(Metrics, InvertedQuadIsCounted) {
  QuadMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(2, 1, 0), Point3(0, 2, 0), Point3(1.5, 1, 0)};
  mesh.quads = {{0, 1, 2, 3}};
  const Metrics metrics = compute_metrics(mesh, testing::uniform_field(0));
  EXPECT_LT(metrics.min_scaled_jacobian, 0.0);
  EXPECT_EQ(metrics.inverted_elements, 1u);
  EXPECT_EQ(metrics.max_e_g, 1.0);
}

// Corners 2·10^308 apart are finite, but their differences overflow: no score of that quad (or triangle) is a
// number. They are counted and left out; the unit square alone gives the means (at 45° its e_d is 1).
TEST(Metrics, ElementsWhoseScoresOverflowAreCountedAndLeftOut) {
  QuadMesh mesh = testing::structured_quads(1, 1);
  const double far = 1e308;
  for (const Point3& p : {Point3(-far, -far, 0), Point3(far, -far, 0), Point3(far, far, 0), Point3(-far, far, 0)})
    mesh.vertices.push_back(p);
  mesh.quads.push_back({4, 5, 6, 7});
  mesh.triangles.push_back({4, 5, 6});
  const Metrics metrics = compute_metrics(mesh, testing::uniform_field(45));
  EXPECT_EQ(metrics.quads, 2u);
  EXPECT_EQ(metrics.triangles, 1u);
  EXPECT_EQ(metrics.unmeasured_elements, 2u);
  EXPECT_NEAR(metrics.mean_e_d, 1.0, 1e-14);
  EXPECT_NEAR(metrics.mean_e_g, 0.0, 1e-15);
  EXPECT_NEAR(metrics.max_e_g, 0.0, 1e-15);
  EXPECT_NEAR(metrics.min_scaled_jacobian, 1.0, 1e-15);
  EXPECT_EQ(metrics.inverted_elements, 0u);
}

TEST(Metrics, MinimumScaledJacobianCoversTheTriangles) {
  // A unit square (scaled Jacobian 1) and a leftover right isosceles triangle beside it, whose worst corners are
  // 45°: sin 45° normalised by sin 60° = (√2 / 2)·(2 / √3) = √(2/3).
  QuadMesh mesh = testing::structured_quads(1, 1);
  const auto right = static_cast<Index>(mesh.vertices.size());
  mesh.vertices.push_back(Point3(2, 0, 0));
  mesh.triangles.push_back({1, right, 3});  // (1,0), (2,0), (1,1): the right angle at (1,0)
  const Metrics metrics = compute_metrics(mesh, testing::uniform_field(0));
  EXPECT_NEAR(metrics.min_scaled_jacobian, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_EQ(metrics.inverted_elements, 0u);
}

TEST(Metrics, NoElementMeasuredLeavesZeroMeansAndSaysSo) {
  QuadMesh mesh;
  const double far = 1e308;
  mesh.vertices = {Point3(-far, -far, 0), Point3(far, -far, 0), Point3(far, far, 0), Point3(-far, far, 0)};
  mesh.quads = {{0, 1, 2, 3}};
  const Metrics metrics = compute_metrics(mesh, testing::uniform_field(30));
  EXPECT_EQ(metrics.unmeasured_elements, 1u);
  EXPECT_EQ(metrics.mean_e_d, 0.0);
  EXPECT_EQ(metrics.mean_e_g, 0.0);
}

// The metrics' max_warp_deg (WarpMaximum per block, which skips warp_deg where a quad cannot raise the maximum) is
// the largest finite warp_deg over the quads, bit for bit, on a saddle's quad-dominant mesh (quads of every warp up
// to the feature angle) on 1 to 3 threads.
TEST(Metrics, MaxWarpIsTheLargestWarpOfAnyQuadOnEveryThreadCount) {
  TriMesh saddle = testing::perturbed_grid(120, 120, 0.2, 7);  // 28,800 triangles
  for (Point3& p : saddle.vertices) {
    const double u = p.x() / 60 - 1, v = p.y() / 60 - 1;
    p.z() = 30 * (u * u - v * v);
  }
  ConvertOptions options;
  options.pairing = PairingStrategy::kGreedy;
  const ConvertResult r = convert(saddle, options);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  double expected = 0;
  for (const auto& quad : r.mesh.quads) {
    const double w = warp_deg(corners3(r.mesh.vertices, quad));
    if (std::isfinite(w)) expected = std::max(expected, w);
  }
  EXPECT_GT(expected, 1.0);  // a surface's quads, not a plane's
  EXPECT_EQ(std::bit_cast<uint64_t>(r.metrics.max_warp_deg), std::bit_cast<uint64_t>(expected));
  MeshField field;
  TriMesh checked = saddle;
  MeshCheck check = validate_and_orient(checked);
  ASSERT_TRUE(build_field(checked, check.adjacency, options.field, {}, 1, field).is_ok());
  const FieldView view(field, checked);
  for (int threads = 1; threads <= 3; ++threads) {
    EXPECT_EQ(std::bit_cast<uint64_t>(compute_metrics(r.mesh, view, threads).max_warp_deg),
              std::bit_cast<uint64_t>(expected))
        << threads << " threads";
  }
}

}  // namespace
}  // namespace quadify
