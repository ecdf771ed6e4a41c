#include "quadify/pipeline.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <thread>
#include <vector>

#include "fixtures.hpp"
#include "quadify/quality.hpp"
#include "quadify/smoothing.hpp"

namespace quadify {
namespace {

ConvertOptions with_grid(double degrees, double weight) {
  ConvertOptions options;
  options.weight = weight;
  options.field.source = FieldSource::kGrid;
  options.field.grid = testing::uniform_grid(degrees);
  return options;
}

size_t boundary_edge_count(const QuadMesh& mesh) {
  const EdgeTopology topo = build_edge_topology(mesh.vertices.size(), mesh.quads, mesh.triangles);
  size_t n = 0;
  for (uint8_t c : topo.edge_face_count) n += c == 1;
  return n;
}

size_t boundary_edge_count(const TriMesh& mesh) {
  QuadMesh as_quads;
  as_quads.vertices = mesh.vertices;
  as_quads.triangles = mesh.triangles;
  return boundary_edge_count(as_quads);
}

TEST(Pipeline, InvariantsOverIrregularMeshes) {
  const auto meshes = testing::irregular_meshes();
  size_t gmsh_made = 0;
  for (const auto& m : meshes) gmsh_made += m.name.ends_with(".msh");
  ASSERT_GE(gmsh_made, 5u) << "the gmsh-made fixtures in tests/data were not read";
  for (const auto& [name, input] : meshes) {
    for (bool all_quad : {false, true}) {
      for (FieldSource source : {FieldSource::kBoundary, FieldSource::kGrid}) {
        ConvertOptions options = with_grid(25, 0.5);
        options.field.source = source;
        options.all_quad = all_quad;
        const ConvertResult r = convert(input, options);
        const std::string what = name + (all_quad ? " all-quad" : " quad-dominant");
        ASSERT_TRUE(r.status.is_ok()) << what << ": " << r.status.message();
        // Each input triangle is used exactly once (by one element, or by the four or three of a split one).
        std::vector<int> uses(input.triangles.size(), 0);
        std::set<std::array<int32_t, 2>> parents;
        for (const auto& s : r.mesh.quad_sources) parents.insert(s);
        for (const auto& s : parents)
          for (int32_t t : s)
            if (t != kNone) ++uses[t];
        for (int32_t t : r.mesh.triangle_sources) ++uses[t];
        for (size_t t = 0; t < uses.size(); ++t) ASSERT_EQ(uses[t], 1) << what << " triangle " << t;
        // Area is preserved.
        const double area = testing::area(input);
        EXPECT_NEAR(testing::area(r.mesh), area, 1e-12 * area) << what;
        // Conforming: no edge has more than two elements, and the boundary is the input's (halved when split).
        const EdgeTopology topo = build_edge_topology(r.mesh.vertices.size(), r.mesh.quads, r.mesh.triangles);
        for (uint8_t c : topo.edge_face_count) ASSERT_LE(c, 2) << what;
        EXPECT_EQ(boundary_edge_count(r.mesh), (all_quad ? 2 : 1) * boundary_edge_count(input)) << what;
        // No inverted element before smoothing, checked independently of the metrics.
        for (const auto& q : r.mesh.quads) {
          const Quad g = corners(r.mesh.vertices, q);
          ASSERT_GT(triangle_signed_area(g[0], g[1], g[2]), 0.0) << what;
          ASSERT_GT(triangle_signed_area(g[0], g[2], g[3]), 0.0) << what;
          ASSERT_TRUE(is_strictly_convex(g)) << what;
        }
        EXPECT_EQ(r.metrics.inverted_elements, 0u) << what;
        EXPECT_GT(r.metrics.min_scaled_jacobian, 0.0) << what;
        EXPECT_EQ(r.metrics.quads, r.mesh.quads.size());
        EXPECT_EQ(r.metrics.triangles, r.mesh.triangles.size());
        if (all_quad) {
          EXPECT_TRUE(r.mesh.triangles.empty()) << what;
        }
      }
    }
  }
}

TEST(Pipeline, WeightTradesShapeForAlignmentAsInTable1) {
  // The paper's Table 1 trend on one fixed irregular mesh and a field at 30°.
  // The paper's method: greedy pairing (repair, the default, re-pairs leftovers whatever their alignment).
  const TriMesh mesh = testing::perturbed_grid(30, 30, 0.2, 42);
  ConvertOptions shape_options = with_grid(30, 0.0), aligned_options = with_grid(30, 1.0);
  shape_options.pairing = aligned_options.pairing = PairingStrategy::kGreedy;
  const ConvertResult shape = convert(mesh, shape_options);
  const ConvertResult aligned = convert(mesh, aligned_options);
  ASSERT_TRUE(shape.status.is_ok() && aligned.status.is_ok());
  EXPECT_LT(aligned.metrics.mean_e_d, 0.8 * shape.metrics.mean_e_d);
  EXPECT_LT(shape.metrics.mean_e_g, 0.8 * aligned.metrics.mean_e_g);
}

TEST(Pipeline, SampleFieldOfUniformSamplesPairsLikeTheUniformGrid) {
  const TriMesh mesh = testing::perturbed_grid(10, 10, 0.2, 5);
  ConvertOptions options = with_grid(0, 0.7);
  const ConvertResult by_grid = convert(mesh, options);
  options.field.source = FieldSource::kSamples;
  options.field.samples.points = {Point2(0, 0), Point2(10, 10), Point2(3, 7)};
  options.field.samples.directions.assign(3, Point2(1, 0));
  const ConvertResult by_samples = convert(mesh, options);
  ASSERT_TRUE(by_grid.status.is_ok() && by_samples.status.is_ok());
  EXPECT_EQ(by_grid.mesh.quads, by_samples.mesh.quads);
}

TEST(Pipeline, SmoothingKeepsTheBoundaryAndTheArea) {
  const TriMesh mesh = testing::perturbed_grid(12, 12, 0.2, 9);
  ConvertOptions options = with_grid(0, 0.5);
  options.all_quad = true;
  options.smoothing_iterations = 5;
  const ConvertResult r = convert(mesh, options);
  ASSERT_TRUE(r.status.is_ok());
  EXPECT_NEAR(testing::area(r.mesh), 144.0, 1e-9);  // boundary nodes fixed on the 12 × 12 square
}

TEST(Pipeline, OptionFaultsAndMeshFaultsAreReportedTogether) {
  TriMesh mesh = testing::structured_grid(2, 2);
  mesh.triangles[3][0] = 99;
  ConvertOptions options;
  options.weight = std::nan("");
  options.smoothing_iterations = -1;
  const ConvertResult r = convert(mesh, options);
  ASSERT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  ASSERT_EQ(r.status.fault_count(), 3u);
  EXPECT_EQ(r.status.faults()[0].kind, FaultKind::kIndexOutOfRange);
  EXPECT_EQ(r.status.faults()[0].index, 3);
  EXPECT_EQ(r.status.faults()[1].kind, FaultKind::kBadWeight);
  EXPECT_EQ(r.status.faults()[2].kind, FaultKind::kBadOption);
  EXPECT_NE(r.status.faults()[2].message.find("smoothing_iterations"), std::string::npos);
}

TEST(Pipeline, WeightOutsideTheUnitIntervalAndBadGridResolution) {
  ConvertOptions options;
  options.weight = 1.5;
  options.field.max_grid_points_per_axis = 1;
  const ConvertResult r = convert(testing::structured_grid(2, 2), options);
  ASSERT_EQ(r.status.fault_count(), 2u);
  EXPECT_EQ(r.status.faults()[0].kind, FaultKind::kBadWeight);
  EXPECT_EQ(r.status.faults()[1].kind, FaultKind::kBadOption);
}

TEST(Pipeline, RepairMaxPathCostMustBePositiveAndBoundsWhatRepairTakes) {
  for (double bad : {0.0, -1.0, std::nan("")}) {
    ConvertOptions options;
    options.pairing = PairingStrategy::kRepair;
    options.repair_max_path_cost = bad;
    const ConvertResult r = convert(testing::structured_grid(2, 2), options);
    ASSERT_EQ(r.status.fault_count(), 1u) << bad;
    EXPECT_EQ(r.status.faults()[0].kind, FaultKind::kBadOption);
    EXPECT_NE(r.status.faults()[0].message.find("repair_max_path_cost"), std::string::npos);
  }
  // With no bound, repair reaches the most quads on these small meshes (repair_test checks that against LEMON),
  // so it leaves no more triangles than with the default bound; no bound makes an invalid element.
  for (const auto& named : testing::irregular_meshes()) {
    size_t previous = SIZE_MAX;
    for (double bound : {0.05, 2.0, std::numeric_limits<double>::infinity()}) {
      ConvertOptions options;
      options.pairing = PairingStrategy::kRepair;
      options.repair_max_path_cost = bound;
      const ConvertResult r = convert(named.mesh, options);
      ASSERT_TRUE(r.status.is_ok()) << r.status.message();
      EXPECT_EQ(r.metrics.inverted_elements, 0u) << named.name;
      if (bound == std::numeric_limits<double>::infinity()) {
        EXPECT_LE(r.mesh.triangles.size(), previous) << named.name;
      }
      previous = r.mesh.triangles.size();
    }
  }
}

TEST(Pipeline, CancellationStopsTheRunAndProgressIsReported) {
  const TriMesh mesh = testing::structured_grid(200, 200);
  RunControl control;
  std::set<Stage> stages;
  bool fractions_ok = true;
  control.progress = [&](Stage stage, double fraction) {
    stages.insert(stage);
    fractions_ok = fractions_ok && fraction >= 0 && fraction <= 1;
  };
  ASSERT_TRUE(convert(mesh, {}, control).status.is_ok());
  EXPECT_TRUE(fractions_ok);
  EXPECT_TRUE(stages.count(Stage::kValidate) && stages.count(Stage::kScoring) && stages.count(Stage::kField));

  std::atomic<int> polls{0};  // control.hpp: `cancelled` may be called from several threads
  control.cancelled = [&] { return ++polls > 3; };
  const ConvertResult r = convert(mesh, {}, control);
  EXPECT_EQ(r.status.code(), StatusCode::kCancelled);
  EXPECT_TRUE(r.mesh.quads.empty());
}

// control.hpp promises progress on the caller's thread, so a caller may keep plain (unsynchronised) state in it.
// Several blocks per stage on several threads: a call from a worker shows as a foreign thread id here, and as a
// data race on `calls` under ThreadSanitizer.
TEST(Pipeline, ProgressIsReportedOnTheCallersThreadOnly) {
  const TriMesh mesh = testing::structured_grid(300, 300);  // 180 000 triangles: 6 blocks of 32 768
  ConvertOptions options;
  options.threads = 4;
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::thread::id> calls;  // deliberately not synchronised
  RunControl control;
  control.progress = [&](Stage, double) { calls.push_back(std::this_thread::get_id()); };
  ASSERT_TRUE(convert(mesh, options, control).status.is_ok());
  ASSERT_FALSE(calls.empty());
  size_t foreign = 0;
  for (const std::thread::id id : calls) foreign += id != caller ? 1 : 0;
  EXPECT_EQ(foreign, 0u) << "of " << calls.size() << " progress calls";
}

TEST(Pipeline, WarningsNameReorientedTrianglesAndUnusedVertices) {
  TriMesh mesh = testing::structured_grid(2, 2);
  std::swap(mesh.triangles[0][1], mesh.triangles[0][2]);
  mesh.vertices.push_back(Point3(50, 50, 0));
  const ConvertResult r = convert(mesh, {});
  ASSERT_TRUE(r.status.is_ok());
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("1 clockwise"), std::string::npos);
  EXPECT_NE(r.warnings[1].find("1 vertices"), std::string::npos);
}

TEST(Pipeline, StageTimesAddUpToAtMostTheTotal) {
  const ConvertResult r = convert(testing::perturbed_grid(40, 40, 0.2, 3), {});
  ASSERT_TRUE(r.status.is_ok());
  double sum = 0;
  for (double ms : r.stage_ms) {
    EXPECT_GE(ms, 0.0);
    sum += ms;
  }
  EXPECT_LE(sum, r.total_ms + 1e-9);
}

// The method has no length scale: a mesh scaled by 1e90 or 1e-90 (edges well inside the validated range) pairs
// the same triangles and scores the same, with the given field and with the boundary fields built from the mesh.
TEST(Pipeline, ScalingTheMeshChangesNothingWithinTheValidatedRange) {
  const TriMesh mesh = testing::perturbed_grid(12, 9, 0.25, 3);
  for (const int source : {0, 1, 2}) {  // a grid, the §4.4 boundary field, the harmonic boundary field
    ConvertOptions options = with_grid(30, 0.5);
    if (source > 0) options.field = {};
    if (source == 2) options.field.source = FieldSource::kBoundaryLaplace;
    options.pairing = PairingStrategy::kRepair;
    const ConvertResult unit = convert(mesh, options);
    ASSERT_TRUE(unit.status.is_ok()) << unit.status.message();
    for (const double scale : {1e90, 1e-90}) {
      TriMesh scaled = mesh;
      for (Point3& p : scaled.vertices) p *= scale;
      const ConvertResult r = convert(scaled, options);
      ASSERT_TRUE(r.status.is_ok()) << scale << ": " << r.status.message();
      EXPECT_EQ(r.mesh.quads, unit.mesh.quads) << scale << " field " << source;
      EXPECT_EQ(r.mesh.triangles, unit.mesh.triangles) << scale << " field " << source;
      EXPECT_NEAR(r.metrics.mean_e_g, unit.metrics.mean_e_g, 1e-9) << scale << " field " << source;
      EXPECT_NEAR(r.metrics.mean_e_d, unit.metrics.mean_e_d, 1e-9) << scale << " field " << source;
      EXPECT_NEAR(r.metrics.min_scaled_jacobian, unit.metrics.min_scaled_jacobian, 1e-9)
          << scale << " field " << source;
      EXPECT_EQ(r.metrics.unmeasured_elements, 0u) << scale << " field " << source;
    }
  }
}

TEST(Pipeline, SameInputSameOutput) {
  const TriMesh mesh = testing::perturbed_grid(25, 25, 0.2, 8);
  const ConvertResult a = convert(mesh, {}), b = convert(mesh, {});
  EXPECT_EQ(a.mesh.quads, b.mesh.quads);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
}

}  // namespace
}  // namespace quadify

namespace quadify {
namespace {

// With remesh, guarded smoothing ends with the search of the quads still far from square: convert's all-quad + smooth 5
// is the remeshed triangulation converted again (without remesh: the second pass) and then searched
// (descend_on_smoothed_quads), bit for bit; with plain Laplacian smoothing, or without remesh, nothing is searched.
// Red when convert leaves out the search, or runs it after Laplacian smoothing or on a mesh of no remesh.
TEST(Pipeline, RemeshsGuardedSmoothingEndsWithTheSearchOfTheQuadsFarFromSquare) {
  const TriMesh mesh = testing::perturbed_grid(12, 9, 0.2, 1);
  const DirectionField field = testing::uniform_field(30);
  auto same_vertices = [](const QuadMesh& a, const QuadMesh& b) {
    return a.vertices.size() == b.vertices.size() &&
           std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Point3)) == 0;
  };
  for (const SmoothingMethod method : {SmoothingMethod::kGuarded, SmoothingMethod::kLaplacian}) {
    SCOPED_TRACE(method == SmoothingMethod::kGuarded ? "guarded" : "laplacian");
    ConvertOptions options = with_grid(30, 0.5);
    options.all_quad = true;
    options.smoothing_iterations = 5;
    options.smoothing = method;
    options.retriangulate = Retriangulation::kRemesh;
    const ConvertResult remeshed = convert(mesh, options);
    ASSERT_TRUE(remeshed.status.is_ok()) << remeshed.status.message();
    options.retriangulate = Retriangulation::kNone;
    const ConvertResult again = convert(remeshed.retriangulated, options);
    ASSERT_TRUE(again.status.is_ok()) << again.status.message();
    QuadMesh searched = again.mesh;
    const size_t moves = descend_on_smoothed_quads(searched, FieldView(field), {}, 1);
    ASSERT_GT(moves, 0u);
    EXPECT_EQ(remeshed.mesh.quads, again.mesh.quads);
    EXPECT_TRUE(same_vertices(remeshed.mesh, method == SmoothingMethod::kGuarded ? searched : again.mesh));
    EXPECT_FALSE(same_vertices(searched, again.mesh));
  }
}

TEST(Pipeline, GuardedSmoothingNeverInvertsAnElementAndNeverLowersTheWorst) {
  for (const auto& [name, mesh] : testing::irregular_meshes()) {
    for (bool all_quad : {false, true}) {
      ConvertOptions options;
      options.all_quad = all_quad;
      const ConvertResult raw = convert(mesh, options);
      options.smoothing_iterations = 10;
      options.smoothing = SmoothingMethod::kGuarded;
      const ConvertResult smoothed = convert(mesh, options);
      ASSERT_TRUE(raw.status.is_ok() && smoothed.status.is_ok()) << name;
      EXPECT_EQ(smoothed.metrics.inverted_elements, 0u) << name;
      for (const auto& q : smoothed.mesh.quads) {
        const auto& V = smoothed.mesh.vertices;
        ASSERT_GT(scaled_jacobian(corners(V, q)), 0.0) << name;
      }
      EXPECT_GE(smoothed.metrics.min_scaled_jacobian, raw.metrics.min_scaled_jacobian) << name;
      const double area = testing::area(mesh);
      EXPECT_NEAR(testing::area(smoothed.mesh), area, 1e-9 * area) << name;  // boundary nodes stay
    }
  }
}

}  // namespace
}  // namespace quadify

namespace quadify {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every stage in fixed blocks: the whole result, bit for bit, whatever the thread count. The mesh has several
// blocks of triangles (32k) and of vertices in the adjacency's vertex ranges (16k), regions and a tagged line.
TEST(Pipeline, EveryStageGivesTheSameBitsOnOneTwoOrThreeThreads) {
  TriMesh mesh = testing::perturbed_grid(200, 200, 0.2, 21);  // 80,000 triangles, 40,401 vertices
  ASSERT_GT(mesh.triangles.size(), 2u << 15);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) mesh.regions.push_back(t < 50000 ? 1 : 2);
  for (Index i = 0; i < 200; ++i) mesh.tagged_edges.push_back({120 * 201 + i, 120 * 201 + i + 1, 9});
  for (const PairingStrategy pairing : {PairingStrategy::kGreedy, PairingStrategy::kRepair}) {
    for (const bool all_quad : {false, true}) {
      ConvertOptions options = with_grid(30, 0.5);
      options.pairing = pairing;
      options.all_quad = all_quad;
      options.threads = 1;
      const ConvertResult one = convert(mesh, options);
      ASSERT_TRUE(one.status.is_ok()) << one.status.message();
      for (const int threads : {2, 3}) {
        options.threads = threads;
        const ConvertResult r = convert(mesh, options);
        const std::string what = std::to_string(threads) + " threads, pairing " +
                                 std::to_string(static_cast<int>(pairing)) + (all_quad ? ", all-quad" : "");
        ASSERT_TRUE(r.status.is_ok()) << what;
        EXPECT_EQ(r.mesh.quads, one.mesh.quads) << what;
        EXPECT_EQ(r.mesh.triangles, one.mesh.triangles) << what;
        EXPECT_EQ(r.mesh.quad_sources, one.mesh.quad_sources) << what;
        EXPECT_EQ(r.mesh.triangle_sources, one.mesh.triangle_sources) << what;
        EXPECT_EQ(r.mesh.quad_regions, one.mesh.quad_regions) << what;
        EXPECT_EQ(r.mesh.tagged_edges.size(), one.mesh.tagged_edges.size()) << what;
        ASSERT_EQ(r.mesh.vertices.size(), one.mesh.vertices.size()) << what;
        EXPECT_EQ(
            std::memcmp(r.mesh.vertices.data(), one.mesh.vertices.data(), one.mesh.vertices.size() * sizeof(Point3)), 0)
            << what;
        const Metrics &x = r.metrics, &y = one.metrics;
        EXPECT_TRUE(same_bits(x.mean_e_g, y.mean_e_g) && same_bits(x.mean_e_d, y.mean_e_d) && same_bits(x.e_t, y.e_t) &&
                    same_bits(x.e_t_interior, y.e_t_interior) && same_bits(x.max_e_g, y.max_e_g) &&
                    same_bits(x.min_scaled_jacobian, y.min_scaled_jacobian) &&
                    same_bits(x.max_warp_deg, y.max_warp_deg) && same_bits(x.max_aspect_ratio, y.max_aspect_ratio))
            << what;
        EXPECT_EQ(r.warnings, one.warnings) << what;
      }
    }
  }
}

// Faults found in blocks are listed as a serial pass lists them, on any thread count.
TEST(Pipeline, FaultsAreTheSameListOnOneTwoOrThreeThreads) {
  TriMesh mesh = testing::perturbed_grid(200, 200, 0.2, 22);
  for (size_t t = 1000; t < mesh.triangles.size(); t += 9000) mesh.triangles.push_back(mesh.triangles[t]);  // repeats
  std::swap(mesh.triangles[70000][0], mesh.triangles[70000][1]);  // a fold in the last block (a clockwise turn)
  mesh.vertices[40000].x() = std::numeric_limits<double>::quiet_NaN();
  ConvertOptions options;
  options.threads = 1;
  const ConvertResult one = convert(mesh, options);
  ASSERT_EQ(one.status.code(), StatusCode::kInvalidArgument);
  ASSERT_GE(one.status.faults().size(), 10u) << one.status.message();
  for (const int threads : {2, 3}) {
    options.threads = threads;
    const ConvertResult r = convert(mesh, options);
    ASSERT_EQ(r.status.faults().size(), one.status.faults().size()) << threads;
    for (size_t i = 0; i < r.status.faults().size(); ++i) {
      EXPECT_EQ(r.status.faults()[i].kind, one.status.faults()[i].kind) << threads << " fault " << i;
      EXPECT_EQ(r.status.faults()[i].index, one.status.faults()[i].index) << threads << " fault " << i;
      EXPECT_EQ(r.status.faults()[i].message, one.status.faults()[i].message) << threads << " fault " << i;
    }
  }
}

}  // namespace
}  // namespace quadify
