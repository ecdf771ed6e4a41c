#include "field_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "fixtures.hpp"
#include "quadify/mesh_io.hpp"
#include "quadify/metrics.hpp"
#include "quadify/quality.hpp"

namespace quadify::client {
namespace {

std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::path(QUADIFY_TEST_SCRATCH_DIR) / name;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = scratch(name);
  std::ofstream(path) << text;
  return path;
}

// Angle of a line field modulo 90° (cross symmetry), computed here with no client code.
double cross_angle_error_degrees(const Point2& a, const Point2& b) {
  const double delta = std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x());
  const double d = std::fabs(std::remainder(delta * 180 / std::numbers::pi, 90.0));
  return d;
}

TEST(FieldSpec, ParsesEveryForm) {
  std::string error;
  auto spec = parse_field_spec("boundary", error);
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->kind, FieldKind::kBoundary);
  spec = parse_field_spec("boundary:laplace", error);
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->kind, FieldKind::kBoundary);
  EXPECT_EQ(spec->boundary, FieldSource::kBoundaryLaplace);
  spec = parse_field_spec("uniform:30", error);
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->kind, FieldKind::kUniform);
  EXPECT_EQ(spec->degrees, 30);
  spec = parse_field_spec("direction:1,-2,0.5", error);
  ASSERT_TRUE(spec) << error;
  EXPECT_EQ(spec->kind, FieldKind::kDirection);
  EXPECT_EQ(spec->direction, Point3(1, -2, 0.5));
  for (const char* bad : {"direction:1,2", "direction:0,0,0", "direction:1,2,x"}) {
    EXPECT_FALSE(parse_field_spec(bad, error)) << bad;
    EXPECT_NE(error.find("direction"), std::string::npos) << error;
  }
  spec = parse_field_spec("circular:1.5,-2", error);
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->kind, FieldKind::kCircular);
  EXPECT_EQ(spec->center, Point2(1.5, -2));
  spec = parse_field_spec("radial:0,0", error);
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->kind, FieldKind::kRadial);
  spec = parse_field_spec("samples:dir/f.csv", error);
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->samples, std::filesystem::path("dir/f.csv"));
}

TEST(FieldSpec, RejectsMalformedSpecsWithAMessage) {
  for (const char* text :
       {"", "uniform", "uniform:", "uniform:abc", "uniform:1x", "circular:1", "circular:1,2,3", "radial:a,b",
        "spiral:1", "boundary:1", "boundary:", "boundary:idw,2", "samples:", "uniform:nan"}) {
    std::string error;
    EXPECT_FALSE(parse_field_spec(text, error)) << text;
    EXPECT_FALSE(error.empty()) << text;
  }
}

TEST(SamplesCsv, ReadsHeaderCommentsAndData) {
  const auto path = write_file("good.csv", "x,y,dx,dy\n# a comment\n0,0,1,0\n\n 1.5 , 2 , 0 , -1 \n");
  FieldSamples samples;
  std::string error;
  ASSERT_TRUE(read_samples_csv(path, samples, error)) << error;
  ASSERT_EQ(samples.points.size(), 2u);
  EXPECT_EQ(samples.points[1], Point2(1.5, 2));
  EXPECT_EQ(samples.directions[1], Point2(0, -1));
}

TEST(SamplesCsv, ReadsSamplesInSpace) {
  const auto path = write_file("space.csv", "x,y,z,dx,dy,dz\n0,0,1,1,0,0\n1.5,2,-3,0,0,2\n");
  FieldSamples samples;
  std::string error;
  ASSERT_TRUE(read_samples_csv(path, samples, error)) << error;
  ASSERT_EQ(samples.points.size(), 2u);
  EXPECT_EQ(samples.point3(1), Point3(1.5, 2, -3));
  EXPECT_EQ(samples.direction3(1), Point3(0, 0, 2));  // along z only: a direction on a surface, not zero
  EXPECT_EQ(samples.direction3(0), Point3(1, 0, 0));
  // The first sample line decides: a four-column line in a six-column file is named.
  EXPECT_FALSE(read_samples_csv(write_file("mixed.csv", "0,0,1,1,0,0\n1,1,1,0\n"), samples, error));
  EXPECT_NE(error.find("mixed.csv:2: expected six finite numbers x,y,z,dx,dy,dz"), std::string::npos) << error;
  EXPECT_FALSE(read_samples_csv(write_file("zero3.csv", "0,0,1,0,0,0\n"), samples, error));
  EXPECT_NE(error.find("zero3.csv:1: the direction (dx, dy, dz) is zero"), std::string::npos) << error;
  EXPECT_FALSE(read_samples_csv(write_file("five.csv", "0,0,1,1,0\n"), samples, error));
  EXPECT_NE(error.find("five.csv:1: expected four finite numbers x,y,dx,dy or six"), std::string::npos) << error;
}

TEST(SamplesCsv, NamesTheBadLine) {
  FieldSamples samples;
  std::string error;
  EXPECT_FALSE(read_samples_csv(write_file("bad.csv", "0,0,1,0\n1,1,1,0\n2,2,one,0\n"), samples, error));
  EXPECT_NE(error.find("bad.csv:3:"), std::string::npos) << error;
  EXPECT_FALSE(read_samples_csv(write_file("short.csv", "0,0,1\n"), samples, error));
  EXPECT_NE(error.find("short.csv:1:"), std::string::npos) << error;
  EXPECT_FALSE(read_samples_csv(write_file("zero.csv", "0,0,1,0\n3,4,0,0\n"), samples, error));
  EXPECT_NE(error.find("zero.csv:2:"), std::string::npos) << error;
  EXPECT_FALSE(read_samples_csv(write_file("empty.csv", "# nothing\n"), samples, error));
  EXPECT_FALSE(read_samples_csv(scratch("missing.csv"), samples, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

TEST(AnalyticGrid, UniformIsExactEverywhere) {
  std::string error;
  const FieldSpec spec = *parse_field_spec("uniform:30", error);
  const TriMesh mesh = testing::structured_grid(4, 3, 0.5);
  const AnalyticGrid grid = analytic_grid(spec, field_check_points(mesh), Averaging::kCross);
  const DirectionField field = DirectionField::from_grid(grid.grid, Averaging::kCross);
  const Point2 expected(std::cos(std::numbers::pi / 6), std::sin(std::numbers::pi / 6));
  for (const Point3& p : mesh.vertices) EXPECT_LT(cross_angle_error_degrees(field.direction_at(xy(p)), expected), 1e-9);
}

// The grid holds the analytic direction at its points, and interpolation stays within 0.5° over the mesh.
void expect_within_half_degree(const char* text, const TriMesh& mesh, Averaging averaging) {
  std::string error;
  const FieldSpec spec = *parse_field_spec(text, error);
  const AnalyticGrid grid = analytic_grid(spec, field_check_points(mesh), averaging);
  EXPECT_FALSE(grid.warning) << text << ": " << *grid.warning;
  const GridSpec& s = grid.grid.spec;
  for (int j = 0; j < s.ny; j += 7) {
    for (int i = 0; i < s.nx; i += 5) {
      const Point2 p = s.origin + Point2(i * s.spacing.x(), j * s.spacing.y());
      const Point2 r = p - spec.center;
      const Point2 exact = spec.kind == FieldKind::kCircular ? Point2(-r.y(), r.x()) : r;
      EXPECT_LT(cross_angle_error_degrees(grid.grid.directions[static_cast<size_t>(j) * s.nx + i], exact), 1e-9);
    }
  }
  // Random points inside random triangles of the mesh: an independent sampling of "over the mesh".
  const DirectionField field = DirectionField::from_grid(grid.grid, averaging);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0, 1);
  std::uniform_int_distribution<size_t> pick(0, mesh.triangles.size() - 1);
  double worst = 0;
  for (int n = 0; n < 2000; ++n) {
    const auto& t = mesh.triangles[pick(random)];
    double u = unit(random), v = unit(random);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Point2 a = xy(mesh.vertices[t[0]]), b = xy(mesh.vertices[t[1]]), c = xy(mesh.vertices[t[2]]);
    const Point2 p = a + u * (b - a) + v * (c - a);
    const Point2 r = p - spec.center;
    const Point2 exact = spec.kind == FieldKind::kCircular ? Point2(-r.y(), r.x()) : r;
    worst = std::max(worst, cross_angle_error_degrees(field.direction_at(p), exact));
  }
  EXPECT_LE(worst, 0.5) << text;
}

// An annulus-like ring of triangles about (0.3, -0.2): the centre itself is not on the mesh.
TriMesh ring_mesh() {
  TriMesh mesh;
  const int around = 48, across = 4;
  for (int j = 0; j <= across; ++j) {
    for (int i = 0; i < around; ++i) {
      const double r = 0.25 + 0.75 * j / across, a = 2 * std::numbers::pi * i / around;
      mesh.vertices.emplace_back(0.3 + r * std::cos(a), -0.2 + r * std::sin(a), 0);
    }
  }
  for (int j = 0; j < across; ++j) {
    for (int i = 0; i < around; ++i) {
      const Index a = j * around + i, b = j * around + (i + 1) % around, c = a + around, d = b + around;
      mesh.triangles.push_back({a, b, d});
      mesh.triangles.push_back({a, d, c});
    }
  }
  return mesh;
}

TEST(AnalyticGrid, CircularAndRadialWithinHalfADegree) {
  expect_within_half_degree("circular:0.3,-0.2", ring_mesh(), Averaging::kCross);
  expect_within_half_degree("radial:0.3,-0.2", ring_mesh(), Averaging::kCross);
  expect_within_half_degree("circular:0.3,-0.2", ring_mesh(), Averaging::kPaper);
  expect_within_half_degree("circular:-3,2", testing::structured_grid(6, 4, 0.5), Averaging::kCross);
}

TEST(AnalyticGrid, CentreInsideTheMeshIsReportedNotHidden) {
  std::string error;
  // 0.05 from the midpoint of a diagonal: no 32-point grid can follow the field there.
  const FieldSpec spec = *parse_field_spec("circular:2.45,2.5", error);
  const AnalyticGrid grid =
      analytic_grid(spec, field_check_points(testing::structured_grid(5, 5)), Averaging::kCross, 0.5, 32);
  ASSERT_TRUE(grid.warning);
  EXPECT_NE(grid.warning->find("centre"), std::string::npos);
  for (const Point2& d : grid.grid.directions) EXPECT_GT(d.norm(), 0);  // no grid point on the singularity
}

TEST(DirectionError, UsesTheAveragingsSymmetry) {
  EXPECT_NEAR(direction_error_degrees(Point2(1, 0), Point2(0, 1), Averaging::kCross), 0, 1e-12);
  EXPECT_NEAR(direction_error_degrees(Point2(1, 0), Point2(0, 1), Averaging::kPaper), 90, 1e-12);
  EXPECT_NEAR(direction_error_degrees(Point2(1, 0), Point2(-1, 0), Averaging::kPaper), 0, 1e-12);
  EXPECT_NEAR(direction_error_degrees(Point2(1, 0), Point2(1, 1), Averaging::kCross), 45, 1e-12);
  EXPECT_EQ(direction_error_degrees(Point2(0, 0), Point2(1, 1), Averaging::kCross), 90);
}

TEST(FieldForMesh, BoundaryFieldFollowsAStraightBoundary) {
  const QuadMesh quads = testing::structured_quads(8, 2, 1.0);
  std::string error;
  DirectionField field;
  ASSERT_TRUE(build_field_for_mesh(quads, FieldSpec{}, Averaging::kCross, field, error)) << error;
  // Along the long bottom edge the boundary field is along x (or y: the same cross).
  EXPECT_LT(direction_error_degrees(field.direction_at(Point2(4, 0.05)), Point2(1, 0), Averaging::kCross), 1.0);
}

// A circular field turns without bound at its centre, so no grid of at most 128 points a side interpolates it within
// 0.5° at a vertex 0.001 away: convert warns, and metrics, which builds the same grid from the same spec, must warn
// alike (it used to drop the note).
TEST(FieldForMesh, AnalyticFieldTooFastForItsGridIsReportedAsConvertReportsIt) {
  const QuadMesh quads = testing::structured_quads(8, 8, 1.0);
  std::string error;
  const auto spec = parse_field_spec("circular:4.001,4", error);
  ASSERT_TRUE(spec) << error;
  DirectionField field;
  std::vector<std::string> notes;
  ASSERT_TRUE(build_field_for_mesh(quads, *spec, Averaging::kCross, field, error, &notes)) << error;
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("turns too fast near its centre (4.001, 4)"), std::string::npos) << notes[0];

  const TriMesh triangles = testing::structured_grid(8, 8, 1.0);
  FieldOptions options;
  std::vector<std::string> convert_notes;
  ASSERT_TRUE(make_field_options(*spec, triangles, Averaging::kCross, options, convert_notes, error)) << error;
  EXPECT_EQ(convert_notes, notes);
}

// A unit square, a bow tie (an inverted quad) and a quad collapsed onto a segment: the analytic field does not
// depend on the mesh being a valid triangulation, so e_d is measured against it on every quad. Eq. 7 by hand at
// 30°: an edge along an axis gives max(cos 30°, sin 30°) = cos 30°; the bow tie's diagonal sides (±1, ±1)/√2
// give cos 15°.
TEST(FieldForMesh, AnalyticFieldMeasuresDegenerateAndInvertedQuads) {
  QuadMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(2, 0, 0), Point3(0, 1, 0),  Point3(1, 1, 0),
                   Point3(2, 1, 0), Point3(3, 0, 0), Point3(4, 0, 0), Point3(2.5, 0, 0)};
  mesh.quads = {{0, 1, 4, 3}, {1, 2, 4, 5}, {2, 6, 7, 8}};  // square; bow tie; zero area, all corners on y = 0
  std::string error;
  const auto spec = parse_field_spec("uniform:30", error);
  ASSERT_TRUE(spec) << error;
  DirectionField field;
  ASSERT_TRUE(build_field_for_mesh(mesh, *spec, Averaging::kCross, field, error)) << error;
  const double c30 = std::cos(std::numbers::pi / 6), c15 = std::cos(std::numbers::pi / 12);
  for (const Point2& p : {Point2(0.5, 0.5), Point2(1.5, 0.5), Point2(3, 0)}) {
    EXPECT_LT(cross_angle_error_degrees(field.direction_at(p), Point2(c30, 0.5)), 1e-9) << p.transpose();
  }
  const double axis_aligned = (2 + std::sqrt(2.0)) * (1 - c30);
  const double bow_tie = (2 + std::sqrt(2.0)) * (1 - (c30 + c15) / 2);
  const Metrics metrics = compute_metrics(mesh, field);
  EXPECT_NEAR(metrics.mean_e_d, (2 * axis_aligned + bow_tie) / 3, 1e-12);
  EXPECT_EQ(metrics.inverted_elements, 2u);
}

// Without the all-quad split and smoothing, a converted mesh has the input's vertices and boundary sides, and its
// quads hold the input's triangles: the boundary field metrics builds from it is the conversion's own, to rounding.
TEST(FieldForMesh, BoundaryFieldOfAConvertedMeshIsTheConversionsOwn) {
  for (const auto& [name, input] : testing::irregular_meshes()) {
    for (const PairingStrategy pairing : {PairingStrategy::kGreedy, PairingStrategy::kRepair}) {
      ConvertOptions options;
      options.pairing = pairing;
      const ConvertResult result = convert(input, options);
      ASSERT_TRUE(result.status.is_ok()) << name << ": " << result.status.message();
      DirectionField field;
      std::string error;
      ASSERT_TRUE(build_field_for_mesh(result.mesh, FieldSpec{}, Averaging::kCross, field, error)) << name << error;
      const DirectionField conversions = build_field(input, options.field);
      ASSERT_EQ(field.spec().nx, conversions.spec().nx) << name;
      ASSERT_EQ(field.spec().ny, conversions.spec().ny) << name;
      for (const auto& q : result.mesh.quads) {
        const Point2 c = quad_centroid(corners(result.mesh.vertices, q));
        EXPECT_LT(direction_error_degrees(field.direction_at(c), conversions.direction_at(c), Averaging::kCross), 1e-9)
            << name << " at " << c.transpose();
      }
      const Metrics metrics = compute_metrics(result.mesh, field);
      EXPECT_NEAR(metrics.mean_e_d, result.metrics.mean_e_d, 1e-12) << name;
      EXPECT_NEAR(metrics.mean_e_g, result.metrics.mean_e_g, 1e-12) << name;
    }
  }
}

// `quadify metrics` on a surface: the field built on the output's own triangles (each quad cut along q1–q3) is the
// conversion's, so a conversion's output without split or smoothing measures as the conversion measured it.
TEST(FieldOnCut, ASurfaceOutputMeasuresAsItsConversionDid) {
  for (const char* name : {"hood", "saddle", "bent_sheet"}) {
    io::ReadResult read = io::read_mesh(testing::data_dir() / "surfaces" / (std::string(name) + ".msh"));
    ASSERT_TRUE(read.ok) << read.error;
    TriMesh input;
    std::string error;
    ASSERT_TRUE(io::to_tri_mesh(read.mesh, input, error)) << error;
    for (const FieldSource source : {FieldSource::kDirection, FieldSource::kBoundary, FieldSource::kBoundaryLaplace}) {
      SCOPED_TRACE(std::string(name) + " source " + std::to_string(static_cast<int>(source)));
      ConvertOptions options;
      options.field.source = source;
      options.field.direction = Point3(1, 0.3, 0.2);
      const ConvertResult converted = convert(input, options);
      ASSERT_TRUE(converted.status.is_ok()) << converted.status.message();
      QuadMesh output = converted.mesh;  // as a file holds it: no sources
      output.quad_sources.clear();
      output.triangle_sources.clear();
      output.tagged_edges.clear();
      const TriMesh cut = cut_into_triangles(output);
      MeshField field;
      std::vector<std::string> warnings;
      ASSERT_TRUE(build_field_on_cut(cut, output.triangles.size(), options.field, 30, field, warnings).is_ok());
      set_cut_sources(output);
      const Metrics m = compute_metrics(output, FieldView(field, cut));
      // The harmonic field is a CG solve to a tolerance, on triangles numbered otherwise here: close, not equal.
      EXPECT_NEAR(m.mean_e_d, converted.metrics.mean_e_d, source == FieldSource::kBoundaryLaplace ? 1e-4 : 1e-12);
      EXPECT_EQ(m.mean_e_g, converted.metrics.mean_e_g);
      EXPECT_EQ(m.max_warp_deg, converted.metrics.max_warp_deg);
      EXPECT_EQ(m.unmeasured_elements, 0u);
    }
  }
}

}  // namespace
// ---- found by fuzzing (tests/fuzz/fuzz_field_spec) ----

// The first finding: check points 1e232 apart made the box's diagonal overflow, and the grid's size a NaN cast to
// int (undefined; the sanitized suite stops on it). Now the grid is finite and holds unit directions.
TEST(AnalyticGrid, HugeCoordinatesGiveAFiniteGridOfUnitDirections) {
  std::string error;
  for (const char* text : {"radial:0,0", "circular:0,0", "radial:1e300,-1e300", "uniform:45"}) {
    const FieldSpec spec = *parse_field_spec(text, error);
    const AnalyticGrid grid =
        analytic_grid(spec, {{-1e232, 4}, {4, 43}, {3, 4}, {1e308, -1e308}}, Averaging::kCross, 0.5, 64);
    const GridSpec& s = grid.grid.spec;
    EXPECT_GE(s.nx, 2) << text;
    EXPECT_GE(s.ny, 2) << text;
    EXPECT_TRUE(s.origin.allFinite() && s.spacing.allFinite() && s.spacing.minCoeff() > 0) << text;
    ASSERT_EQ(grid.grid.directions.size(), static_cast<size_t>(s.nx) * static_cast<size_t>(s.ny)) << text;
    for (const Point2& d : grid.grid.directions) {
      EXPECT_NEAR(std::hypot(d.x(), d.y()), 1.0, 1e-12) << text << ": " << d.transpose();
    }
    ASSERT_TRUE(grid.warning) << text;
    EXPECT_NE(grid.warning->find("outside the field's grid"), std::string::npos) << *grid.warning;
  }
}

// The second finding (in the final 10-minute run): a check point (2, inf) left the box's lower corner at inf
// above its upper one, and the grid's size NaN again. Non-finite points are left out of the box and the error.
TEST(AnalyticGrid, NonFiniteCheckPointsAreLeftOut) {
  std::string error;
  const FieldSpec spec = *parse_field_spec("circular:0,0", error);
  for (const std::vector<Point2>& points : std::vector<std::vector<Point2>>{
           {{2, INFINITY}}, {{NAN, 1}, {3, 4}}, {{-INFINITY, -INFINITY}, {1, 1}, {2, 3}}}) {
    const AnalyticGrid grid = analytic_grid(spec, points, Averaging::kCross, 0.5, 64);
    const GridSpec& s = grid.grid.spec;
    EXPECT_TRUE(s.origin.allFinite() && s.spacing.allFinite() && s.spacing.minCoeff() > 0) << points[0].transpose();
    ASSERT_EQ(grid.grid.directions.size(), static_cast<size_t>(s.nx) * static_cast<size_t>(s.ny));
    for (const Point2& d : grid.grid.directions) EXPECT_NEAR(std::hypot(d.x(), d.y()), 1.0, 1e-12);
    EXPECT_TRUE(std::isfinite(grid.max_error_degrees));
  }
}

// Beyond 1e154 Point2::norm() overflows; the direction must not become zero there.
TEST(AnalyticDirection, FarFromTheCentreIsStillAUnitVector) {
  std::string error;
  const double s = std::sqrt(0.5);
  EXPECT_LT((analytic_direction(*parse_field_spec("radial:0,0", error), {1e200, 1e200}) - Point2(s, s)).norm(), 1e-15);
  EXPECT_LT((analytic_direction(*parse_field_spec("circular:0,0", error), {1e200, 1e200}) - Point2(-s, s)).norm(),
            1e-15);
}

// An angle is taken modulo 360 before it becomes radians: huge angles keep their direction (and 1e308 degrees
// no longer overflows to a NaN direction).
TEST(AnalyticDirection, HugeAnglesAreReducedExactly) {
  std::string error;
  const double turns = std::ldexp(1.0, 40);  // 360·2^40 + 30 is exact in a double
  const Point2 d = analytic_direction(*parse_field_spec("uniform:" + std::to_string(360 * turns + 30), error), {0, 0});
  EXPECT_LT((d - Point2(std::sqrt(3.0) / 2, 0.5)).norm(), 1e-12) << d.transpose();
  const Point2 huge = analytic_direction(*parse_field_spec("uniform:1e308", error), {0, 0});
  EXPECT_NEAR(huge.norm(), 1.0, 1e-12) << huge.transpose();
}

}  // namespace quadify::client
