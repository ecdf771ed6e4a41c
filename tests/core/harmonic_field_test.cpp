#include "quadify/field/harmonic.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <thread>

#include "angles.hpp"
#include "fixtures.hpp"
#include "quadify/mesh_io.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/validation.hpp"

namespace quadify {
namespace {

// How far apart two crosses are, in degrees (0 … 45): directions modulo 90°.
double cross_difference_degrees(const Point2& a, const Point2& b) {
  const double d = std::fmod(std::abs(std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x())) * 180 / M_PI, 90.0);
  return std::min(d, 90.0 - d);
}

// Mesh read from tests/data, validated (so counter-clockwise) with its adjacency.
struct Loaded {
  TriMesh mesh;
  TriAdjacency adjacency;
};

Loaded load(const std::string& name) {
  const io::ReadResult read = io::read_mesh(testing::data_dir() / name);
  EXPECT_TRUE(read.ok) << read.error;
  Loaded out;
  std::string error;
  EXPECT_TRUE(io::to_tri_mesh(read.mesh, out.mesh, error)) << error;
  MeshCheck check = validate_and_orient(out.mesh);
  EXPECT_TRUE(check.status.is_ok()) << check.status.message();
  out.adjacency = std::move(check.adjacency);
  return out;
}

DirectionField laplace_field(const TriMesh& mesh, const FieldSamples& samples = {}) {
  const TriAdjacency adjacency = build_adjacency(mesh);
  DirectionField field;
  const Status status = boundary_harmonic_field(mesh, adjacency, samples, {}, {}, field);
  EXPECT_TRUE(status.is_ok()) << status.message();
  return field;
}

Point2 centroid(const TriMesh& mesh, size_t t) {
  const auto& tri = mesh.triangles[t];
  return (xy(mesh.vertices[tri[0]]) + xy(mesh.vertices[tri[1]]) + xy(mesh.vertices[tri[2]])) / 3;
}

// ---------------------------------------------------------------------------------------------------------------
// The harmonic solve

TEST(HarmonicSolve, ReproducesLinearFunctionsOnAnIrregularMesh) {
  // A linear function is harmonic and lies in the P1 space, so the Galerkin solution is exactly it.
  // 80 × 60 cells: enough unknowns (4661) for the multigrid to build a coarse level.
  const TriMesh mesh = testing::perturbed_grid(80, 60, 0.22, 7);
  const TriAdjacency adjacency = build_adjacency(mesh);
  const std::vector<uint8_t> fixed = boundary_vertices(mesh.vertices.size(), adjacency.topology);
  auto linear = [](const Point2& p) {
    return Point2(0.3 + 0.7 * p.x() - 0.2 * p.y(), -1.1 + 0.05 * p.x() + 0.4 * p.y());
  };
  for (HarmonicSolver solver : {HarmonicSolver::kCholesky, HarmonicSolver::kConjugateGradient,
                                HarmonicSolver::kConjugateGradientDiagonal, HarmonicSolver::kMultigrid}) {
    std::vector<Point2> values(mesh.vertices.size(), Point2::Zero());
    size_t interior = 0;
    for (size_t v = 0; v < values.size(); ++v) {
      if (fixed[v]) values[v] = linear(xy(mesh.vertices[v]));
      interior += !fixed[v];
    }
    HarmonicOptions options;
    options.solver = solver;
    options.tolerance = 1e-13;
    HarmonicStats stats;
    ASSERT_TRUE(solve_harmonic(mesh, adjacency.topology, fixed, values, {}, options, {}, &stats).is_ok());
    EXPECT_EQ(stats.unknowns, interior);
    if (solver == HarmonicSolver::kMultigrid) {
      EXPECT_GE(stats.levels, 2u);
      EXPECT_LT(stats.iterations, 60);
    }
    const double tolerance = solver == HarmonicSolver::kCholesky ? 1e-12 : 1e-9;
    for (size_t v = 0; v < values.size(); ++v) {
      EXPECT_NEAR(values[v].x(), linear(xy(mesh.vertices[v])).x(), tolerance) << "vertex " << v;
      EXPECT_NEAR(values[v].y(), linear(xy(mesh.vertices[v])).y(), tolerance) << "vertex " << v;
    }
  }
}

TEST(HarmonicSolve, SoftConstraintAtAVertexPullsItsValueByTheExpectedAmount) {
  // Square of 2 × 2 cells, one free vertex (the centre, valence 6 on this grid). Its row is
  // diag·z − Σ w·z_boundary = λ·(value − z); with the boundary at 0 and the value 1, z = λ / (diag + λ).
  const TriMesh mesh = testing::structured_grid(2, 2);
  const TriAdjacency adjacency = build_adjacency(mesh);
  std::vector<uint8_t> fixed = boundary_vertices(mesh.vertices.size(), adjacency.topology);
  std::vector<Point2> values(mesh.vertices.size(), Point2::Zero());
  const Index centre = 4;
  ASSERT_FALSE(fixed[centre]);
  SoftConstraint c;
  const auto& t = mesh.triangles[0];  // (0,0) (1,0) (1,1): the centre is its third corner
  c.vertices = t;
  c.barycentric = {0, 0, 1};
  ASSERT_EQ(t[2], centre);
  c.value = Point2(1, 0);
  c.weight = 3;
  ASSERT_TRUE(solve_harmonic(mesh, adjacency.topology, fixed, values, {c}).is_ok());
  // The centre's cotangent weights: axis edges get ½(cot 45° + cot 45°) = 1, diagonal edges ½(0 + 0) = 0.
  const double diag = 4.0;
  EXPECT_NEAR(values[centre].x(), 3 / (diag + 3), 1e-14);
  EXPECT_NEAR(values[centre].y(), 0.0, 1e-14);
}

TEST(HarmonicSolve, UnusedVerticesAndMeshesWithoutInteriorVertices) {
  TriMesh mesh = testing::structured_grid(1, 1);  // two triangles, all four vertices on the boundary
  mesh.vertices.emplace_back(7, 7, 0);            // used by no triangle
  const TriAdjacency adjacency = build_adjacency(mesh);
  std::vector<uint8_t> fixed = boundary_vertices(mesh.vertices.size(), adjacency.topology);
  std::vector<Point2> values(mesh.vertices.size(), Point2(0.5, 0.5));
  values[4] = Point2(9, 9);
  HarmonicStats stats;
  ASSERT_TRUE(solve_harmonic(mesh, adjacency.topology, fixed, values, {}, {}, {}, &stats).is_ok());
  EXPECT_EQ(stats.unknowns, 0u);
  EXPECT_EQ(values[4], Point2(9, 9));

  DirectionField field;
  ASSERT_TRUE(boundary_harmonic_field(mesh, adjacency, {}, {}, {}, field).is_ok());
  EXPECT_LT(cross_difference_degrees(field.direction_at(Point2(0.3, 0.6)), Point2(1, 0)), 1e-9);
}

TEST(HarmonicSolve, CancellationStopsItAndLeavesTheOutputAlone) {
  const TriMesh mesh = testing::perturbed_grid(20, 20, 0.2, 3);
  const TriAdjacency adjacency = build_adjacency(mesh);
  RunControl control;
  std::atomic<int> polls{0};
  control.cancelled = [&] { return ++polls > 1; };  // the second poll says stop
  DirectionField field = DirectionField::from_grid(
      {{Point2(0, 0), Point2(1, 1), 2, 2}, {Point2(0, 1), Point2(0, 1), Point2(0, 1), Point2(0, 1)}},
      Averaging::kCross);
  const Status status = boundary_harmonic_field(mesh, adjacency, {}, {}, control, field);
  EXPECT_EQ(status.code(), StatusCode::kCancelled);
  EXPECT_FALSE(field.is_mesh_field());
  for (HarmonicSolver solver : {HarmonicSolver::kCholesky, HarmonicSolver::kConjugateGradient,
                                HarmonicSolver::kConjugateGradientDiagonal, HarmonicSolver::kMultigrid}) {
    for (int after = 0; after < 3; ++after) {
      polls = 0;
      control.cancelled = [&, after] { return ++polls > after; };
      std::vector<uint8_t> fixed = boundary_vertices(mesh.vertices.size(), adjacency.topology);
      std::vector<Point2> values(mesh.vertices.size(), Point2(1, 0));
      HarmonicOptions options;
      options.solver = solver;
      EXPECT_EQ(solve_harmonic(mesh, adjacency.topology, fixed, values, {}, options, control).code(),
                StatusCode::kCancelled);
      for (const Point2& v : values) ASSERT_EQ(v, Point2(1, 0));
    }
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The boundary field

TEST(BoundaryHarmonicField, SquareIsAlignedWithItsSidesEverywhere) {
  // Every tangent is 0° or 90°, both encode (1, 0), and z ≡ (1, 0) is harmonic.
  for (const TriMesh& mesh : {testing::structured_grid(9, 6, 0.5), testing::perturbed_grid(12, 12, 0.2, 4)}) {
    const DirectionField field = laplace_field(mesh);
    ASSERT_TRUE(field.is_mesh_field());
    for (const Point2& z : field.encoded_values()) {
      EXPECT_NEAR(z.x(), 1.0, 1e-12);
      EXPECT_NEAR(z.y(), 0.0, 1e-12);
    }
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      EXPECT_LT(cross_difference_degrees(field.direction_at(centroid(mesh, t)), Point2(1, 0)), 1e-9);
  }
}

TEST(BoundaryHarmonicField, AnnulusFieldIsCircularUnlikeTheInverseSquareField) {
  // Radii 1 and 2 about the origin. The harmonic z with |z| = 1 on both circles and z = e^{4iφ} there is
  // (A r⁴ + B r⁻⁴)·e^{4iφ} with A + B = 1 and 16 A + B / 16 = 1: its crosses are tangent to the circles.
  const Loaded annulus = load("annulus.msh");
  const TriMesh& mesh = annulus.mesh;
  DirectionField laplace;
  ASSERT_TRUE(boundary_harmonic_field(mesh, annulus.adjacency, {}, {}, {}, laplace).is_ok());
  const DirectionField idw =
      DirectionField::from_samples(boundary_samples(mesh, annulus.adjacency), choose_grid(mesh), Averaging::kCross);
  const double A = (1 - 1 / 16.0) / (16 - 1 / 16.0), B = 1 - A;
  double laplace_sum = 0, idw_sum = 0, laplace_worst = 0, idw_worst = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Point2 p = centroid(mesh, t);
    const Point2 circular(-p.y(), p.x());
    const double e = cross_difference_degrees(laplace.direction_at(p), circular);
    laplace_sum += e;
    laplace_worst = std::max(laplace_worst, e);
    const double e_idw = cross_difference_degrees(idw.direction_at(p), circular);
    idw_sum += e_idw;
    idw_worst = std::max(idw_worst, e_idw);
  }
  const double n = static_cast<double>(mesh.triangles.size());
  EXPECT_LT(laplace_sum / n, 1.0);
  EXPECT_LT(laplace_worst, 3.0);
  EXPECT_LT(laplace_sum / n, 0.25 * idw_sum / n);
  EXPECT_LT(laplace_worst, 0.5 * idw_worst);
  // The magnitude too, at the interior vertices, within the discretisation error of this coarse mesh (36
  // sides on the inner circle, where r⁻⁴ is steepest).
  const std::vector<uint8_t> boundary = boundary_vertices(mesh.vertices.size(), annulus.adjacency.topology);
  double magnitude_sum = 0, magnitude_worst = 0;
  size_t interior = 0;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (boundary[v]) continue;
    const double r = mesh.vertices[v].norm();
    const double e = std::abs(laplace.encoded_values()[v].norm() - (A * std::pow(r, 4) + B / std::pow(r, 4)));
    magnitude_sum += e;
    magnitude_worst = std::max(magnitude_worst, e);
    ++interior;
  }
  EXPECT_LT(magnitude_sum / interior, 0.005);
  EXPECT_LT(magnitude_worst, 0.03);
  std::printf("annulus: Laplace mean %.3f° worst %.3f°, IDW mean %.3f° worst %.3f°; |z| error mean %.4f worst %.4f\n",
              laplace_sum / n, laplace_worst, idw_sum / n, idw_worst, magnitude_sum / interior, magnitude_worst);
}

TEST(BoundaryHarmonicField, CornersHoldTheAverageOfTheirTwoSides) {
  // A right triangle with legs on the axes and hypotenuse at 135°: every boundary vertex but the right-angle
  // corner meets two sides 45° apart, whose crosses (4θ: 0° and 180°) cancel; the corner holds 0°.
  TriMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(2, 0, 0), Point3(0, 2, 0),    Point3(1, 0, 0),
                   Point3(0, 1, 0), Point3(1, 1, 0), Point3(0.5, 0.5, 0)};
  mesh.triangles = {{0, 3, 6}, {3, 5, 6}, {3, 1, 5}, {0, 6, 4}, {6, 5, 4}, {4, 5, 2}};
  const DirectionField field = laplace_field(mesh);
  const auto& z = field.encoded_values();
  EXPECT_NEAR((z[0] - Point2(1, 0)).norm(), 0.0, 1e-15);  // right angle: 0° and 90° both encode (1, 0)
  EXPECT_EQ(z[1], Point2::Zero());                        // 0° and 135°: (1, 0) + (−1, 0)
  EXPECT_EQ(z[2], Point2::Zero());
  EXPECT_NEAR((z[3] - Point2(1, 0)).norm(), 0.0, 1e-15);   // on a side: its own tangent
  EXPECT_NEAR((z[5] - Point2(-1, 0)).norm(), 0.0, 1e-15);  // on the hypotenuse: 135° encodes (−1, 0)
}

TEST(BoundaryHarmonicField, SamplesPullTheFieldTowardThem) {
  const TriMesh mesh = testing::structured_grid(10, 10);
  FieldSamples samples;
  samples.points = {Point2(5.2, 4.9)};
  samples.directions = {at_degrees(20)};
  const DirectionField pulled = laplace_field(mesh, samples);
  const double at_sample =
      std::atan2(pulled.direction_at(samples.points[0]).y(), pulled.direction_at(samples.points[0]).x()) * 180 / M_PI;
  EXPECT_GT(at_sample, 5.0);
  EXPECT_LT(at_sample, 20.0);
  EXPECT_LT(cross_difference_degrees(pulled.direction_at(Point2(0.5, 0.5)), Point2(1, 0)), 1.0);  // the boundary rules
}

TEST(BoundaryHarmonicField, ConvertsEveryFixtureThroughThePipeline) {
  for (const auto& [name, mesh] : testing::irregular_meshes()) {
    ConvertOptions options;
    options.field.source = FieldSource::kBoundaryLaplace;
    const ConvertResult r = convert(mesh, options);
    ASSERT_TRUE(r.status.is_ok()) << name << ": " << r.status.message();
    EXPECT_GT(r.metrics.quads, 0u) << name;
  }
  ConvertOptions bad;
  bad.field.source = FieldSource::kBoundaryLaplace;
  bad.field.samples.points = {Point2(1, 1)};
  bad.field.samples.directions = {Point2(0, 0)};
  const ConvertResult r = convert(testing::structured_grid(3, 3), bad);
  ASSERT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status.faults()[0].kind, FaultKind::kZeroFieldVector);
}

// ---------------------------------------------------------------------------------------------------------------
// Mesh fields and the triangle locator

TEST(MeshField, ReadsEachVertexsOwnValueAtTheVertex) {
  const TriMesh mesh = testing::perturbed_grid(9, 7, 0.2, 11);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-44, 44);
  std::vector<double> degrees(mesh.vertices.size());
  std::vector<Point2> encoded(mesh.vertices.size());
  for (size_t v = 0; v < degrees.size(); ++v) {
    degrees[v] = angle(rng);
    encoded[v] = at_degrees(4 * degrees[v]);
  }
  const DirectionField field = DirectionField::from_vertex_values(mesh, encoded);
  for (size_t v = 0; v < degrees.size(); ++v) {
    const Point2 d = field.direction_at(xy(mesh.vertices[v]));
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::atan2(d.y(), d.x()) * 180 / M_PI, degrees[v], 1e-9) << "vertex " << v;
  }
  // Inside a triangle: the barycentric mix of the encoded values, decoded.
  const auto& t = mesh.triangles[17];
  const Point2 p = 0.2 * xy(mesh.vertices[t[0]]) + 0.5 * xy(mesh.vertices[t[1]]) + 0.3 * xy(mesh.vertices[t[2]]);
  const Point2 z = 0.2 * encoded[t[0]] + 0.5 * encoded[t[1]] + 0.3 * encoded[t[2]];
  const Point2 d = field.direction_at(p);
  EXPECT_NEAR(std::atan2(d.y(), d.x()), std::atan2(z.y(), z.x()) / 4, 1e-9);
}

TEST(MeshField, PointsOutsideTakeTheNearestTrianglesValue) {
  const TriMesh mesh = testing::structured_grid(4, 4);  // vertex (i, j) is j·5 + i
  std::vector<Point2> encoded(mesh.vertices.size(), at_degrees(0));
  encoded[5] = at_degrees(4 * 30);    // (0, 1)
  encoded[10] = at_degrees(4 * 10);   // (0, 2)
  encoded[24] = at_degrees(4 * -25);  // (4, 4)
  const DirectionField field = DirectionField::from_vertex_values(mesh, encoded);
  // Left of the mesh at height 1.5: nearest point (0, 1.5), halfway between vertices 5 and 10.
  const Point2 z = (encoded[5] + encoded[10]) / 2;
  const Point2 left = field.direction_at(Point2(-3, 1.5));
  EXPECT_NEAR(std::atan2(left.y(), left.x()), std::atan2(z.y(), z.x()) / 4, 1e-12);
  const Point2 corner = field.direction_at(Point2(10, 12));  // nearest point: the corner (4, 4)
  EXPECT_NEAR(std::atan2(corner.y(), corner.x()) * 180 / M_PI, -25, 1e-9);
}

TEST(TriangleLocator, AgreesWithBruteForceInsideAndOutside) {
  for (const TriMesh& mesh : {testing::perturbed_grid(23, 17, 0.24, 2), load("annulus.msh").mesh,
                              load("l_shape.msh").mesh, load("graded_square.msh").mesh}) {
    const TriangleLocator locator(mesh);
    Point2 lo = xy(mesh.vertices[0]), hi = lo;
    for (const Point3& p : mesh.vertices) {
      lo = lo.cwiseMin(xy(p));
      hi = hi.cwiseMax(xy(p));
    }
    const Point2 margin = 0.3 * (hi - lo);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> ux(lo.x() - margin.x(), hi.x() + margin.x()),
        uy(lo.y() - margin.y(), hi.y() + margin.y());
    for (int k = 0; k < 2000; ++k) {
      const Point2 p(ux(rng), uy(rng));
      const TriangleLocator::Location at = locator.locate(p);
      ASSERT_NE(at.triangle, kNone);
      const auto& tri = mesh.triangles[at.triangle];
      const Point2 q = at.barycentric[0] * xy(mesh.vertices[tri[0]]) + at.barycentric[1] * xy(mesh.vertices[tri[1]]) +
                       at.barycentric[2] * xy(mesh.vertices[tri[2]]);
      for (double b : at.barycentric) EXPECT_GE(b, -1e-12);
      // Brute force: the distance from p to the nearest triangle (0 inside one).
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& t : mesh.triangles) {
        const Point2 a = xy(mesh.vertices[t[0]]), b = xy(mesh.vertices[t[1]]), c = xy(mesh.vertices[t[2]]);
        auto side = [&](const Point2& u, const Point2& v) {
          return (v.x() - u.x()) * (p.y() - u.y()) - (v.y() - u.y()) * (p.x() - u.x());
        };
        if (side(a, b) >= 0 && side(b, c) >= 0 && side(c, a) >= 0) {
          nearest = 0;
          break;
        }
        for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
          const double s = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
          nearest = std::min(nearest, (u + s * (v - u) - p).norm());
        }
      }
      EXPECT_NEAR((q - p).norm(), nearest, 1e-12) << "point " << p.transpose();
    }
  }
}

TEST(MeshField, DirectionAtFromTwoThreadsMatchesOneThread) {
  const TriMesh mesh = testing::perturbed_grid(40, 40, 0.2, 8);
  const DirectionField field = laplace_field(mesh);
  std::vector<Point2> points;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) points.push_back(centroid(mesh, t));
  std::vector<Point2> one(points.size()), two(points.size());
  for (size_t k = 0; k < points.size(); ++k) one[k] = field.direction_at(points[k]);
  auto half = [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) two[k] = field.direction_at(points[k]);
  };
  std::thread other(half, 0, points.size() / 2);
  half(points.size() / 2, points.size());
  other.join();
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace quadify
