// The gmsh-made fixtures in tests/data: each reads, and each has the topology and area of the shape it meshes
// (Euler characteristic V - E + F = 1 - holes; areas from the geometry in scripts/make-fixtures).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

const std::filesystem::path kData = QUADIFY_TEST_DATA_DIR;

struct Summary {
  size_t faces = 0;
  size_t edges = 0;
  size_t boundary_edges = 0;
  double area = 0;
  double min_area = INFINITY;
};

Summary summarize(const QuadMesh& m) {
  std::map<std::pair<Index, Index>, int> uses;
  Summary s;
  auto face = [&](const auto& f) {
    for (size_t k = 0; k < f.size(); ++k) {
      const Index a = f[k], b = f[(k + 1) % f.size()];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
    double area = 0;
    for (size_t k = 1; k + 1 < f.size(); ++k)
      area += signed_area(xy(m.vertices[f[0]]), xy(m.vertices[f[k]]), xy(m.vertices[f[k + 1]]));
    s.area += area;
    s.min_area = std::min(s.min_area, area);
    ++s.faces;
  };
  for (const auto& t : m.triangles) face(t);
  for (const auto& q : m.quads) face(q);
  s.edges = uses.size();
  for (const auto& [edge, count] : uses) s.boundary_edges += count == 1;
  return s;
}

// A regular n-gon inscribed in a circle of radius r: what a meshed circle's boundary encloses.
double inscribed_polygon_area(double r, size_t n) { return 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n); }

struct Shape {
  const char* file;
  int holes;
  double area;       // of the exact shape
  double tolerance;  // for curved boundaries, which the mesh approximates by chords
  size_t min_triangles, max_triangles;
};

class Fixture : public ::testing::TestWithParam<Shape> {};

TEST_P(Fixture, HasTheTopologyAndAreaOfItsShape) {
  const Shape& shape = GetParam();
  const ReadResult r = read_mesh(kData / shape.file);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.notes.empty()) << ::testing::PrintToString(r.notes);
  EXPECT_TRUE(r.mesh.quads.empty());
  EXPECT_GE(r.mesh.triangles.size(), shape.min_triangles);
  EXPECT_LE(r.mesh.triangles.size(), shape.max_triangles);
  const Summary s = summarize(r.mesh);
  const auto euler =
      static_cast<long>(r.mesh.vertices.size()) - static_cast<long>(s.edges) + static_cast<long>(s.faces);
  EXPECT_EQ(euler, 1 - shape.holes);
  EXPECT_NEAR(s.area, shape.area, shape.tolerance);
  EXPECT_GT(s.min_area, 0) << "gmsh orients plane surfaces counter-clockwise";
  TriMesh tri;
  std::string error;
  ASSERT_TRUE(to_tri_mesh(r.mesh, tri, error)) << error;
  EXPECT_EQ(tri.triangles.size(), r.mesh.triangles.size());
}

// The meshed boundary of a circle of radius r lies within r (1 - cos(pi / n)) of it, n >= 2 pi r / h chords.
INSTANTIATE_TEST_SUITE_P(Data, Fixture,
                         ::testing::Values(Shape{"plate_hole.msh", 1, 8 - std::numbers::pi * 0.25, 0.02, 500, 750},
                                           Shape{"plate_hole_delaunay.msh", 1, 8 - std::numbers::pi * 0.25, 0.02, 500,
                                                 800},
                                           Shape{"l_shape.msh", 0, 3, 1e-12, 330, 500},
                                           Shape{"annulus.msh", 1, 3 * std::numbers::pi, 0.08, 650, 950},
                                           Shape{"graded_square.msh", 0, 1, 1e-12, 850, 1200},
                                           Shape{"two_regions.msh", 0, 2, 1e-12, 150, 300}),
                         [](const ::testing::TestParamInfo<Shape>& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           return name;
                         });

TEST(Fixtures, CurvedBoundariesLieOnTheirCircles) {
  // Plate hole: centre (1.4, 1), radius 0.5. Annulus: centre (0, 0), radii 1 and 2.
  const ReadResult plate = read_mesh(kData / "plate_hole.msh");
  ASSERT_TRUE(plate.ok) << plate.error;
  size_t on_hole = 0;
  for (const auto& p : plate.mesh.vertices) {
    const double d = (xy(p) - Point2(1.4, 1)).norm();
    EXPECT_GE(d, 0.5 - 1e-9);
    on_hole += std::abs(d - 0.5) < 1e-9;
  }
  EXPECT_GE(on_hole, 18u);  // 2 pi 0.5 / 0.17 chords
  const ReadResult ring = read_mesh(kData / "annulus.msh");
  ASSERT_TRUE(ring.ok) << ring.error;
  for (const auto& p : ring.mesh.vertices) {
    EXPECT_GE(p.norm(), 1 - 1e-9);
    EXPECT_LE(p.norm(), 2 + 1e-9);
  }
  EXPECT_NEAR(summarize(ring.mesh).area, inscribed_polygon_area(2, 72) - inscribed_polygon_area(1, 36), 0.05);
}

TEST(Fixtures, GradedSquareIsFinestAtTheOrigin) {
  const ReadResult r = read_mesh(kData / "graded_square.msh");
  ASSERT_TRUE(r.ok) << r.error;
  double near_sum = 0, far_sum = 0;
  int near = 0, far = 0;
  for (const auto& t : r.mesh.triangles) {
    const auto& V = r.mesh.vertices;
    const Point2 c = (xy(V[t[0]]) + xy(V[t[1]]) + xy(V[t[2]])) / 3;
    const double a = signed_area(xy(V[t[0]]), xy(V[t[1]]), xy(V[t[2]]));
    if (c.norm() < 0.15) near_sum += a, ++near;
    if (c.norm() > 0.9) far_sum += a, ++far;
  }
  ASSERT_GT(near, 0);
  ASSERT_GT(far, 0);
  EXPECT_LT(near_sum / near, 0.1 * far_sum / far);
}

TEST(Fixtures, FrontalDelaunayAndDelaunayVariantsDiffer) {
  const ReadResult frontal = read_mesh(kData / "plate_hole.msh");
  const ReadResult delaunay = read_mesh(kData / "plate_hole_delaunay.msh");
  ASSERT_TRUE(frontal.ok && delaunay.ok);
  EXPECT_NE(frontal.mesh.triangles.size(), delaunay.mesh.triangles.size());
  EXPECT_NEAR(summarize(frontal.mesh).area, summarize(delaunay.mesh).area, 1e-9);  // same boundary
}

TEST(Fixtures, TwoRegionsWithABottomLine) {
  const ReadResult r = read_mesh(kData / "two_regions.msh");
  ASSERT_TRUE(r.ok) << r.error;
  const auto& V = r.mesh.vertices;
  ASSERT_EQ(r.mesh.triangle_regions.size(), r.mesh.triangles.size());
  double area[3] = {0, 0, 0};
  for (size_t t = 0; t < r.mesh.triangles.size(); ++t) {
    const auto& f = r.mesh.triangles[t];
    const int32_t region = r.mesh.triangle_regions[t];
    ASSERT_TRUE(region == 1 || region == 2) << region;
    const double cx = (V[f[0]].x() + V[f[1]].x() + V[f[2]].x()) / 3;
    EXPECT_EQ(region, cx < 1 ? 1 : 2);  // left square [0,1]², right square [1,2]×[0,1]
    area[region] += signed_area(xy(V[f[0]]), xy(V[f[1]]), xy(V[f[2]]));
  }
  EXPECT_NEAR(area[1], 1, 1e-12);
  EXPECT_NEAR(area[2], 1, 1e-12);
  double length = 0;
  for (const auto& e : r.mesh.tagged_edges) {
    EXPECT_EQ(e.tag, 10);
    EXPECT_EQ(V[e.v0].y(), 0);
    EXPECT_EQ(V[e.v1].y(), 0);
    length += (V[e.v1] - V[e.v0]).norm();
  }
  EXPECT_NEAR(length, 2, 1e-12);
  EXPECT_EQ(r.region_names.at(1), "left");
  EXPECT_EQ(r.region_names.at(2), "right");
  EXPECT_EQ(r.edge_tag_names.at(10), "bottom");
  TriMesh tri;
  std::string error;
  ASSERT_TRUE(to_tri_mesh(r.mesh, tri, error)) << error;
  EXPECT_EQ(tri.regions, r.mesh.triangle_regions);
  EXPECT_EQ(tri.tagged_edges.size(), r.mesh.tagged_edges.size());
}

TEST(Fixtures, MixedQuadsAndTriangles) {
  const ReadResult r = read_mesh(kData / "mixed_quads.msh");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_FALSE(r.mesh.quads.empty());
  ASSERT_FALSE(r.mesh.triangles.empty());
  const auto& V = r.mesh.vertices;
  for (size_t q = 0; q < r.mesh.quads.size(); ++q) {
    EXPECT_EQ(r.mesh.quad_regions[q], 2);
    for (Index v : r.mesh.quads[q]) EXPECT_GE(V[v].x(), 1 - 1e-12);
  }
  for (int32_t region : r.mesh.triangle_regions) EXPECT_EQ(region, 1);
  EXPECT_NEAR(summarize(r.mesh).area, 2, 1e-12);
  TriMesh tri;
  std::string error;
  EXPECT_FALSE(to_tri_mesh(r.mesh, tri, error));
}

}  // namespace
}  // namespace quadify::io::testing
