#include "svg.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace quadify::client
