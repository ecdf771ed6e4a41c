// Wavefront .obj (v and f records; other records ignored) and .off (Object File Format, 0-based faces).
#include <charconv>

#include "reader_support.hpp"

namespace quadify::io::detail {
namespace {

void add_face(Cursor& c, RawMesh& m, const std::vector<Index>& face, size_t face_start) {
  if (face.size() < 3)
    c.fail_at(face_start, "expected at least 3 vertices in a face, found " + std::to_string(face.size()));
  if (face.size() == 3) {
    m.add_triangle(face[0], face[1], face[2], 0);
  } else if (face.size() == 4) {
    m.add_quad(face[0], face[1], face[2], face[3], 0);
  } else {
    m.skip("faces with more than 4 corners");
  }
}

// An OBJ face corner "v", "v/vt", "v//vn" or "v/vt/vn"; negative v counts back from the latest vertex.
Index obj_corner(Cursor& c, std::string_view token, size_t vertex_count) {
  const std::string_view index_text = token.substr(0, token.find('/'));
  const int64_t index = c.parse_int(index_text, "a vertex index");
  const auto n = static_cast<int64_t>(vertex_count);
  const int64_t zero_based = index < 0 ? n + index : index - 1;
  if (index == 0 || zero_based < 0 || zero_based >= n) {
    c.fail("vertex index " + std::to_string(index) + " is out of range: " + std::to_string(vertex_count) +
           " vertices are defined so far");
  }
  return static_cast<Index>(zero_based);
}

}  // namespace

void read_obj(Cursor& c, RawMesh& m) {
  c.set_hash_comments(true);
  std::vector<Index> face;
  while (c.next_content_line()) {
    const std::string_view record = c.line_token("an OBJ record");
    if (record == "v") {
      const double x = c.line_real("the x coordinate");
      const double y = c.line_real("the y coordinate");
      const double z = c.at_line_end() ? 0.0 : c.line_real("the z coordinate");
      m.vertices.push_back({x, y, z});
      check_index_range(c, m.vertices.size(), "vertices");
    } else if (record == "f") {
      const size_t start = c.pos();
      face.clear();
      while (!c.at_line_end()) face.push_back(obj_corner(c, c.line_token("a vertex index"), m.vertices.size()));
      add_face(c, m, face, start);
    } else if (record == "l") {
      m.skip("line records");
    } else if (record == "p") {
      m.skip("point records");
    }
    c.next_line();  // anything else (vt, vn, g, o, s, usemtl, mtllib ...) is ignored
  }
}

void read_off(Cursor& c, RawMesh& m) {
  c.set_hash_comments(true);
  if (!c.next_content_line()) c.fail_here("expected the OFF header, found end of file");
  const std::string_view header = c.line_token("the OFF header");
  if (header != "OFF" && header != "COFF" && header != "NOFF" && header != "CNOFF" && header != "STOFF") {
    c.fail("expected the header OFF (or COFF, NOFF, CNOFF, STOFF), found " + quoted(header));
  }
  if (c.at_line_end() && !c.next_content_line()) c.fail_here("expected the vertex and face counts, found end of file");
  const int64_t vertex_count = c.line_int("the number of vertices");
  const int64_t face_count = c.line_int("the number of faces");
  if (vertex_count < 0 || face_count < 0) c.fail("expected non-negative vertex and face counts");
  c.next_line();  // the edge count, if any, is unused
  c.check_count(static_cast<uint64_t>(vertex_count), 6, "vertices");
  c.check_count(static_cast<uint64_t>(face_count), 8, "faces");
  check_index_range(c, static_cast<uint64_t>(vertex_count), "vertices");
  m.vertices.reserve(static_cast<size_t>(vertex_count));
  for (int64_t i = 0; i < vertex_count; ++i) {
    if (!c.next_content_line())
      c.fail_here("expected " + std::to_string(vertex_count) + " vertices, found " + std::to_string(i));
    const double x = c.line_real("the x coordinate");
    const double y = c.line_real("the y coordinate");
    const double z = c.line_real("the z coordinate");
    m.vertices.push_back({x, y, z});
    c.next_line();  // colours or normals after the coordinates are ignored
  }
  std::vector<Index> face;
  for (int64_t i = 0; i < face_count; ++i) {
    if (!c.next_content_line())
      c.fail_here("expected " + std::to_string(face_count) + " faces, found " + std::to_string(i));
    const size_t start = c.pos();
    const int64_t k = c.line_int("the number of face vertices");
    if (k < 1 || k > 1 << 20) c.fail("expected a positive number of face vertices, found " + std::to_string(k));
    face.clear();
    for (int64_t j = 0; j < k; ++j) {
      const int64_t index = c.line_int("a vertex index");
      if (index < 0 || index >= vertex_count) {
        c.fail("vertex index " + std::to_string(index) + " is out of range [0, " + std::to_string(vertex_count) + ")");
      }
      face.push_back(static_cast<Index>(index));
    }
    add_face(c, m, face, start);
    c.next_line();  // a face colour is ignored
  }
  if (c.next_content_line()) c.fail_here("expected end of file after " + std::to_string(face_count) + " faces");
}

}  // namespace quadify::io::detail
