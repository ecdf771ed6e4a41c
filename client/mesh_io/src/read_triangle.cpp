// Triangle's .node and .ele pair (https://www.cs.cmu.edu/~quake/triangle.node.html, triangle.ele.html).
// Numbering starts at 0 or 1, as the first vertex of the .node file says; the first .ele attribute is the region.
#include <cmath>

#include "reader_support.hpp"

namespace quadify::io::detail {

void read_triangle(Cursor& node, Cursor& ele, RawMesh& m) {
  node.set_hash_comments(true);
  ele.set_hash_comments(true);

  // .node: <# of vertices> <dimension> <# of attributes> <# of boundary markers (0 or 1)>
  if (!node.next_content_line()) node.fail_here("expected the .node header, found end of file");
  const int64_t vertex_count = node.line_int("the number of vertices");
  const int64_t dim = node.line_int("the dimension");
  const int64_t attributes = node.at_line_end() ? 0 : node.line_int("the number of attributes");
  const int64_t markers = node.at_line_end() ? 0 : node.line_int("the number of boundary markers");
  node.expect_line_end("the .node header");
  if (vertex_count <= 0)
    node.fail("expected a positive number of vertices (vertices listed in a .poly file are not supported)");
  if (dim != 2 && dim != 3) node.fail("expected dimension 2 (or 3), found " + std::to_string(dim));
  if (attributes < 0 || markers < 0 || markers > 1) node.fail("expected attribute count >= 0 and marker count 0 or 1");
  node.check_count(static_cast<uint64_t>(vertex_count), 6, "vertices");
  check_index_range(node, static_cast<uint64_t>(vertex_count), "vertices");
  m.vertices.reserve(static_cast<size_t>(vertex_count));
  int64_t base = 0;
  for (int64_t i = 0; i < vertex_count; ++i) {
    if (!node.next_content_line()) {
      node.fail_here("expected " + std::to_string(vertex_count) + " vertices, found " + std::to_string(i));
    }
    const int64_t number = node.line_int("a vertex number");
    if (i == 0) {
      if (number != 0 && number != 1)
        node.fail("expected the first vertex number to be 0 or 1, found " + std::to_string(number));
      base = number;
    } else if (number != base + i) {
      node.fail("expected vertex number " + std::to_string(base + i) + ", found " + std::to_string(number));
    }
    const double x = node.line_real("the x coordinate");
    const double y = node.line_real("the y coordinate");
    const double z = dim == 3 ? node.line_real("the z coordinate") : 0.0;
    for (int64_t a = 0; a < attributes + markers; ++a)
      node.line_real(a < attributes ? "a vertex attribute" : "a boundary marker");
    node.expect_line_end("the vertex");
    m.vertices.push_back({x, y, z});
  }
  if (markers > 0) m.notes.push_back("ignored the vertex boundary markers of the .node file");

  // .ele: <# of triangles> <nodes per triangle> <# of attributes>
  if (!ele.next_content_line()) ele.fail_here("expected the .ele header, found end of file");
  const int64_t triangle_count = ele.line_int("the number of triangles");
  const int64_t corners = ele.line_int("the number of nodes per triangle");
  const int64_t ele_attributes = ele.at_line_end() ? 0 : ele.line_int("the number of attributes");
  ele.expect_line_end("the .ele header");
  if (triangle_count < 0) ele.fail("expected a non-negative number of triangles");
  if (corners != 3 && corners != 6) ele.fail("expected 3 or 6 nodes per triangle, found " + std::to_string(corners));
  if (ele_attributes < 0) ele.fail("expected a non-negative number of attributes");
  ele.check_count(static_cast<uint64_t>(triangle_count), 8, "triangles");
  m.triangles.reserve(static_cast<size_t>(triangle_count));
  m.has_regions = ele_attributes > 0;
  if (ele_attributes > 1)
    m.notes.push_back("used the first of the " + std::to_string(ele_attributes) + " triangle attributes as region");
  if (corners == 6) m.notes.push_back("used the corners of the 6-node triangles and ignored their midpoints");
  for (int64_t i = 0; i < triangle_count; ++i) {
    if (!ele.next_content_line()) {
      ele.fail_here("expected " + std::to_string(triangle_count) + " triangles, found " + std::to_string(i));
    }
    const int64_t number = ele.line_int("a triangle number");
    if (number != base + i)
      ele.fail("expected triangle number " + std::to_string(base + i) + ", found " + std::to_string(number));
    Index v[6];
    for (int64_t k = 0; k < corners; ++k) {
      const int64_t index = ele.line_int("a vertex number");
      if (index < base || index >= base + vertex_count) {
        ele.fail("vertex number " + std::to_string(index) + " is out of range [" + std::to_string(base) + ", " +
                 std::to_string(base + vertex_count - 1) + "]");
      }
      v[k] = static_cast<Index>(index - base);
    }
    int32_t region = 0;
    for (int64_t a = 0; a < ele_attributes; ++a) {
      const double value = ele.line_real("a triangle attribute");
      if (a == 0) {
        if (value != std::floor(value) || std::abs(value) > 2147483647.0) {
          ele.fail("expected an integer region attribute, found " + std::to_string(value));
        }
        region = static_cast<int32_t>(value);
      }
    }
    ele.expect_line_end("the triangle");
    m.add_triangle(v[0], v[1], v[2], region);
  }
}

}  // namespace quadify::io::detail
