#include "quadify/metrics.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "fixtures.hpp"
#include "quadify/pairing.hpp"
#include "quadify/pairing_strategy.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/quality.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"
#include "surface_meshes.hpp"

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

// Each element's figures, by hand: a unit square turned 30° from a field at 0° (e_g 0; eq. 7's sides each
// max(cos 30°, sin 30°): e_d = (2 + √2)(1 − cos 30°)), a 2 × 1 rectangle along it (R = √5 / 2, r = 1 / 2:
// e_g = 1 − √2 / √5; e_d 0), a rhombus of 60° (scaled Jacobian sin 60°; sides at 0° and 60°: e_d = (2 + √2)(1 − (2 +
// 2 sin 60°) / 4)), a right isosceles triangle (√(2/3), no e_g or e_d) and a quad whose scores overflow (all NaN).
TEST(Metrics, EachElementsFiguresAreItsOwnInTheMeshsOrder) {
  const double c = std::cos(std::numbers::pi / 6), s = 0.5, h = std::sqrt(3.0) / 2, far = 1e308;
  QuadMesh mesh;
  mesh.vertices = {Point3(0, 0, 0),      Point3(c, s, 0),     Point3(c - s, s + c, 0), Point3(-s, c, 0),
                   Point3(3, 0, 0),      Point3(5, 0, 0),     Point3(5, 1, 0),         Point3(3, 1, 0),
                   Point3(7, 0, 0),      Point3(8, 0, 0),     Point3(8.5, h, 0),       Point3(7.5, h, 0),
                   Point3(10, 0, 0),     Point3(11, 0, 0),    Point3(10, 1, 0),        Point3(-far, -far, 0),
                   Point3(far, -far, 0), Point3(far, far, 0), Point3(-far, far, 0)};
  mesh.quads = {{0, 1, 2, 3}, {4, 5, 6, 7}, {15, 16, 17, 18}, {8, 9, 10, 11}};
  mesh.triangles = {{12, 13, 14}};
  std::vector<ElementFigures> elements;
  const Metrics metrics = compute_metrics(mesh, testing::uniform_field(0), 0, {}, {}, &elements);
  ASSERT_EQ(elements.size(), 5u);
  const double k = 2 + std::sqrt(2.0);
  EXPECT_NEAR(elements[0].e_g, 0, 1e-12);
  EXPECT_NEAR(elements[0].e_d, k * (1 - c), 1e-12);
  EXPECT_NEAR(elements[0].scaled_jacobian, 1, 1e-12);
  EXPECT_NEAR(elements[1].e_g, 1 - std::sqrt(2.0 / 5.0), 1e-12);
  EXPECT_NEAR(elements[1].e_d, 0, 1e-12);
  EXPECT_NEAR(elements[1].scaled_jacobian, 1, 1e-12);
  EXPECT_TRUE(std::isnan(elements[2].e_g) && std::isnan(elements[2].e_d) && std::isnan(elements[2].scaled_jacobian));
  EXPECT_NEAR(elements[3].e_d, k * (1 - (2 + 2 * h) / 4), 1e-12);
  EXPECT_NEAR(elements[3].scaled_jacobian, h, 1e-12);
  EXPECT_TRUE(std::isnan(elements[4].e_g) && std::isnan(elements[4].e_d));
  EXPECT_NEAR(elements[4].scaled_jacobian, std::sqrt(2.0 / 3.0), 1e-12);
  // The means are the measured quads' means.
  EXPECT_EQ(metrics.unmeasured_elements, 1u);
  EXPECT_NEAR(metrics.mean_e_g, (elements[0].e_g + elements[1].e_g + elements[3].e_g) / 3, 1e-15);
  EXPECT_NEAR(metrics.mean_e_d, (elements[0].e_d + elements[1].e_d + elements[3].e_d) / 3, 1e-15);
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

// Every figure of two Metrics, bit for bit.
void expect_same_metrics(const Metrics& a, const Metrics& b, const std::string& label) {
  const auto bits = [](double x) { return std::bit_cast<uint64_t>(x); };
  EXPECT_EQ(a.quads, b.quads) << label;
  EXPECT_EQ(a.triangles, b.triangles) << label;
  EXPECT_EQ(a.vertices, b.vertices) << label;
  EXPECT_EQ(bits(a.mean_e_g), bits(b.mean_e_g)) << label;
  EXPECT_EQ(bits(a.mean_e_d), bits(b.mean_e_d)) << label;
  EXPECT_EQ(bits(a.e_t), bits(b.e_t)) << label;
  EXPECT_EQ(bits(a.e_t_interior), bits(b.e_t_interior)) << label;
  EXPECT_EQ(bits(a.max_e_g), bits(b.max_e_g)) << label;
  EXPECT_EQ(bits(a.min_scaled_jacobian), bits(b.min_scaled_jacobian)) << label;
  EXPECT_EQ(a.inverted_elements, b.inverted_elements) << label;
  EXPECT_EQ(a.unmeasured_elements, b.unmeasured_elements) << label;
  EXPECT_EQ(bits(a.max_warp_deg), bits(b.max_warp_deg)) << label;
  EXPECT_EQ(bits(a.max_aspect_ratio), bits(b.max_aspect_ratio)) << label;
}

struct FieldCase {
  std::string name;
  TriMesh mesh;
  FieldOptions field;
};

// Planar meshes (the perturbed grids and gmsh meshes of the fixtures) with a uniform and the boundary field, and
// surfaces (a saddle, a cylinder patch, a sphere cap, a sheet bent along a crease) with a direction and the boundary
// field.
std::vector<FieldCase> planar_and_surface_cases() {
  FieldOptions uniform, boundary, direction;
  uniform.source = FieldSource::kGrid;
  uniform.grid = testing::uniform_grid(30);
  direction.source = FieldSource::kDirection;
  direction.direction = Point3(std::cos(0.5), std::sin(0.5), 0.2);
  std::vector<FieldCase> cases;
  for (const auto& [name, mesh] : testing::irregular_meshes()) {
    cases.push_back({name + ", uniform", mesh, uniform});
    cases.push_back({name + ", boundary", mesh, boundary});
  }
  const auto surfaces = testing::curved_surfaces();
  for (const auto& [name, mesh] : surfaces) {
    cases.push_back({name + ", direction", mesh, direction});
    cases.push_back({name + ", boundary", mesh, boundary});
  }
  return cases;
}

// The e_g and e_d scoring keeps for the metrics (score_candidates' figures, picked per quad by quad_figures) are
// the ones the metrics compute for the quads assembly forms, bit for bit, with all three pairings on planar and
// surface meshes, and the node degrees from the pairing are the quad mesh's own; the metrics given them are the
// metrics computing them, except when one figure or degree is off.
TEST(Metrics, FiguresKeptByScoringAreTheOnesTheMetricsCompute) {
  for (const FieldCase& c : planar_and_surface_cases()) {
    TriMesh mesh = c.mesh;
    MeshCheck check = validate_and_orient(mesh);
    ASSERT_TRUE(check.status.is_ok()) << c.name << ": " << check.status.message();
    if (!check.planar) {
      const auto features = feature_edges(check.adjacency, triangle_normals(mesh), 30);
      mesh.tagged_edges.insert(mesh.tagged_edges.end(), features.begin(), features.end());
    }
    MeshField field;
    ASSERT_TRUE(build_field(mesh, check.adjacency, c.field, {}, 1, field).is_ok()) << c.name;
    const FieldView view(field, mesh);
    std::vector<Candidate> sorted;
    std::vector<QuadFigures> by_edge;
    ASSERT_TRUE(score_candidates(mesh, check.adjacency, view, 0.5, sorted, {}, 2, 30, {}, &by_edge));
    sort_candidates(sorted);
    for (const PairingStrategyInfo& strategy : pairing_strategies()) {
      const std::string label = c.name + ", " + std::string(strategy.name);
      const RunControl control;
      const Pairing pairing = strategy.run({mesh, check.adjacency, sorted, 2.0, control, 2}).pairing;
      const QuadMesh quads = assemble(mesh, check.adjacency, pairing, {}, 2);
      ASSERT_GT(quads.quads.size(), 10u) << label;
      const std::vector<QuadFigures> scored = quad_figures(quads, check.adjacency, by_edge, 2);
      ASSERT_EQ(scored.size(), quads.quads.size()) << label;
      // Each quad's figures computed again, as the metrics compute them: planar in (x, y), a surface's quad in its
      // best-fit plane.
      for (size_t i = 0; i < quads.quads.size(); ++i) {
        const auto q3 = corners3(quads.vertices, quads.quads[i]);
        const auto [t0, t1] = quads.quad_sources[i];
        double e_g, e_d;
        if (check.planar) {
          const Quad q = corners(quads.vertices, quads.quads[i]);
          e_g = geometric_irregularity(q);
          e_d = directionality_error(q, view.in_plane(q, t0, t1));
        } else {
          const SurfaceQuad q = surface_quad(q3);
          e_g = geometric_irregularity(q.in_plane);
          e_d = directionality_error(q, view, t0, t1);
        }
        ASSERT_EQ(std::bit_cast<uint64_t>(scored[i].e_g), std::bit_cast<uint64_t>(e_g)) << label << " quad " << i;
        ASSERT_EQ(std::bit_cast<uint64_t>(scored[i].e_d), std::bit_cast<uint64_t>(e_d)) << label << " quad " << i;
      }
      // The node degrees from the pairing are those of the quad mesh's own edges, counted here from its topology.
      const NodeDegrees degrees = paired_node_degrees(mesh, check.adjacency, pairing.mate);
      const EdgeTopology topology = build_edge_topology(quads.vertices.size(), quads.quads, quads.triangles);
      std::vector<uint32_t> degree(quads.vertices.size(), 0);
      std::vector<uint8_t> on_boundary(quads.vertices.size(), 0);
      for (size_t e = 0; e < topology.edges.size(); ++e) {
        for (const Index v : topology.edges[e]) {
          ++degree[v];
          on_boundary[v] |= topology.edge_face_count[e] == 1;
        }
      }
      EXPECT_EQ(degrees.degree, degree) << label;
      EXPECT_EQ(degrees.on_boundary, on_boundary) << label;
      const Metrics computed = compute_metrics(quads, view, 2);
      expect_same_metrics(compute_metrics(quads, view, 2, {}, {scored}), computed, label);
      expect_same_metrics(compute_metrics(quads, view, 2, {}, {scored, &degrees}), computed, label);
      expect_same_metrics(compute_metrics(quads, view, 2, {}, {{}, &degrees}), computed, label);
      // And read: one node's degree one more moves e_t.
      NodeDegrees one_more = degrees;
      ++one_more.degree[quads.quads[quads.quads.size() / 2][0]];
      EXPECT_NE(compute_metrics(quads, view, 2, {}, {scored, &one_more}).e_t, computed.e_t) << label;
      // The metrics do read them: one quad's e_g or e_d off by a thousandth moves the mean.
      std::vector<QuadFigures> off = scored;
      off[off.size() / 2].e_g += 1e-3;
      EXPECT_NE(compute_metrics(quads, view, 2, {}, {off}).mean_e_g, computed.mean_e_g) << label;
      off = scored;
      off[off.size() / 3].e_d += 1e-3;
      EXPECT_NE(compute_metrics(quads, view, 2, {}, {off}).mean_e_d, computed.mean_e_d) << label;
    }
  }
}

// A conversion's metrics (taken from scoring where nothing changes the quads after it) are the ones computed afresh
// from its result, bit for bit, on planar meshes (converted in spatial order) and surfaces, with every pairing, and
// with the split and smoothing (which measure the result).
TEST(Metrics, AConversionsMetricsAreTheMetricsOfItsResult) {
  for (const FieldCase& c : planar_and_surface_cases()) {
    for (const PairingStrategyInfo& strategy : pairing_strategies()) {
      for (const int post : {0, 1, 2}) {  // none, the all-quad split, smoothing
        ConvertOptions options;
        options.field = c.field;
        options.pairing = strategy.strategy;
        options.threads = 2;
        options.all_quad = post == 1;
        options.smoothing_iterations = post == 2 ? 3 : 0;
        const std::string label = c.name + ", " + std::string(strategy.name) + ", post " + std::to_string(post);
        const ConvertResult r = convert(c.mesh, options);
        ASSERT_TRUE(r.status.is_ok()) << label << ": " << r.status.message();
        TriMesh checked = c.mesh;
        MeshCheck check = validate_and_orient(checked);
        if (!check.planar) {
          const auto features = feature_edges(check.adjacency, triangle_normals(checked), options.max_dihedral_deg);
          checked.tagged_edges.insert(checked.tagged_edges.end(), features.begin(), features.end());
        }
        MeshField field;
        ASSERT_TRUE(build_field(checked, check.adjacency, options.field, {}, 1, field).is_ok()) << label;
        expect_same_metrics(r.metrics, compute_metrics(r.mesh, FieldView(field, checked), 1), label);
      }
    }
  }
}

}  // namespace
}  // namespace quadify
