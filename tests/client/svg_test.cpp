#include "svg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "fixtures.hpp"

namespace quadify::client {
namespace {

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Svg, DrawsEveryElementStrokesAndALegend) {
  QuadMesh mesh = testing::structured_quads(4, 3);
  mesh.vertices.push_back(Point3(5, 0, 0));
  mesh.triangles.push_back({4, 20, 9});  // right of the grid's bottom-right square
  DirectionGrid grid;
  grid.spec.origin = Point2(0, 0);
  grid.spec.spacing = Point2(5, 3);
  grid.spec.nx = grid.spec.ny = 2;
  grid.directions.assign(4, Point2(1, 0));
  Metrics metrics;
  metrics.quads = 12;
  metrics.triangles = 1;
  const std::string svg = render_svg(mesh, DirectionField::from_grid(grid, Averaging::kCross), metrics);

  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  const size_t quads_at = svg.find("<g id=\"quads\""), triangles_at = svg.find("<g id=\"triangles\"");
  ASSERT_NE(quads_at, std::string::npos);
  ASSERT_NE(triangles_at, std::string::npos);
  EXPECT_EQ(count(svg.substr(quads_at, triangles_at - quads_at), "<polygon"), 12u);
  const size_t field_at = svg.find("<g id=\"field\"");
  ASSERT_NE(field_at, std::string::npos);
  EXPECT_EQ(count(svg.substr(triangles_at, field_at - triangles_at), "<polygon"), 1u);
  const size_t legend_at = svg.find("<g id=\"legend\"");
  ASSERT_NE(legend_at, std::string::npos);
  EXPECT_EQ(count(svg.substr(field_at, legend_at - field_at), "<line"), 2 * 13u);  // a cross per element
  EXPECT_NE(svg.find("leftover triangle (1)"), std::string::npos);
  EXPECT_NE(svg.find("e_g"), std::string::npos);
}

TEST(Svg, PlainVectorFieldDrawsOneStrokePerElement) {
  const QuadMesh mesh = testing::structured_quads(3, 2);
  DirectionGrid grid;
  grid.spec.spacing = Point2(3, 2);
  grid.spec.nx = grid.spec.ny = 2;
  grid.directions.assign(4, Point2(0, 1));
  const std::string svg = render_svg(mesh, DirectionField::from_grid(grid, Averaging::kPaper), Metrics{});
  const size_t field_at = svg.find("<g id=\"field\""), legend_at = svg.find("<g id=\"legend\"");
  ASSERT_NE(field_at, std::string::npos);
  ASSERT_NE(legend_at, std::string::npos);
  const std::string strokes = svg.substr(field_at, legend_at - field_at);
  EXPECT_EQ(count(strokes, "<line"), 6u);
  // Vertical field: every stroke has x1 == x2.
  for (size_t at = strokes.find("x1=\""); at != std::string::npos; at = strokes.find("x1=\"", at + 1)) {
    const std::string x1 = strokes.substr(at + 4, strokes.find('"', at + 4) - at - 4);
    const size_t x2_at = strokes.find("x2=\"", at);
    const std::string x2 = strokes.substr(x2_at + 4, strokes.find('"', x2_at + 4) - x2_at - 4);
    EXPECT_EQ(x1, x2);
  }
}

// The corners of every <polygon> in document order, as screen points.
std::vector<std::vector<Point2>> polygons(const std::string& svg) {
  std::vector<std::vector<Point2>> out;
  for (size_t at = svg.find("<polygon points=\""); at != std::string::npos;
       at = svg.find("<polygon points=\"", at + 1)) {
    const size_t start = at + 17, end = svg.find('"', start);
    std::vector<Point2> corners;
    std::istringstream in(svg.substr(start, end - start));
    double x, y;
    char comma;
    while (in >> x >> comma >> y) corners.emplace_back(x, y);
    out.push_back(corners);
  }
  return out;
}

DirectionField no_field() {
  DirectionGrid grid;
  grid.spec.spacing = Point2(1, 1);
  grid.spec.nx = grid.spec.ny = 2;
  grid.directions.assign(4, Point2(0, 0));  // no strokes
  return DirectionField::from_grid(grid, Averaging::kCross);
}

TEST(Svg, SurfaceFacesAreDrawnBackToFront) {
  // A quad at z = 1 above a triangle at z = 0: seen from +z the triangle is behind and goes first, though the
  // planar order draws quads first; seen from +x the faces are edge-on lines at one depth and keep that order.
  QuadMesh mesh;
  for (const Point3& p : {Point3(0, 0, 1), Point3(1, 0, 1), Point3(1, 1, 1), Point3(0, 1, 1), Point3(0, 0, 0),
                          Point3(1, 0, 0), Point3(0, 1, 0)}) {
    mesh.vertices.push_back(p);
  }
  mesh.quads.push_back({0, 1, 2, 3});
  mesh.triangles.push_back({4, 5, 6});
  SvgOptions options;
  options.view = SvgView::kZ;
  std::string svg = render_svg(mesh, no_field(), Metrics{}, options);
  ASSERT_NE(svg.find("<g id=\"faces\""), std::string::npos);
  auto shapes = polygons(svg);
  ASSERT_GE(shapes.size(), 2u);
  EXPECT_EQ(shapes[0].size(), 3u);  // the triangle, farther from the viewer
  EXPECT_EQ(shapes[1].size(), 4u);
  mesh.vertices[4].z() = mesh.vertices[5].z() = mesh.vertices[6].z() = 2;  // now the triangle is in front
  shapes = polygons(render_svg(mesh, no_field(), Metrics{}, options));
  EXPECT_EQ(shapes[0].size(), 4u);
  EXPECT_EQ(shapes[1].size(), 3u);
}

TEST(Svg, EachViewLooksAlongItsAxis) {
  // One triangle in the plane x = 0: from +x the screen's right is +y and its up is +z (SVG y grows downward).
  QuadMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(0, 1, 0), Point3(0, 0, 1)};
  mesh.triangles.push_back({0, 1, 2});
  SvgOptions options;
  options.view = SvgView::kX;
  auto t = polygons(render_svg(mesh, no_field(), Metrics{}, options)).at(0);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_GT(t[1].x(), t[0].x() + 100);  // +y to the right
  EXPECT_NEAR(t[1].y(), t[0].y(), 0.01);
  EXPECT_LT(t[2].y(), t[0].y() - 100);  // +z up
  EXPECT_NEAR(t[2].x(), t[0].x(), 0.01);
  options.view = SvgView::kZ;  // edge-on from +z: all three on one vertical line (x = 0)
  t = polygons(render_svg(mesh, no_field(), Metrics{}, options)).at(0);
  EXPECT_NEAR(t[0].x(), t[1].x(), 0.01);
  EXPECT_NEAR(t[0].x(), t[2].x(), 0.01);
}

TEST(Svg, DefaultViewOfATiltedSquareIsAlongItsNormal) {
  // A unit square tilted 30 degrees about the x axis: along its normal it is drawn square; from +z it is not.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  QuadMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, c, s), Point3(0, c, s)};
  mesh.quads.push_back({0, 1, 2, 3});
  auto side = [](const std::vector<Point2>& q, int k) { return (q[(k + 1) % 4] - q[k]).norm(); };
  auto q = polygons(render_svg(mesh, no_field(), Metrics{})).at(0);
  ASSERT_EQ(q.size(), 4u);
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(side(q, k), side(q, 0), 0.05);
  SvgOptions options;
  options.view = SvgView::kZ;
  q = polygons(render_svg(mesh, no_field(), Metrics{}, options)).at(0);
  EXPECT_NEAR(side(q, 1) / side(q, 0), c, 0.01);  // foreshortened by cos 30°
}

TEST(Svg, ViewNames) {
  EXPECT_EQ(parse_view("iso"), SvgView::kIso);
  EXPECT_EQ(parse_view("normal"), SvgView::kNormal);
  EXPECT_EQ(parse_view("w"), std::nullopt);
}

}  // namespace
}  // namespace quadify::client
