// Writes the interop sample mesh to the path given (format from its extension; binary with --binary). The mesh is a
// 3 × 2 grid of cells with corners (1.5 i + 0.25 j, 0.75 j - 0.125, 0), i = 0..3, j = 0..2, vertex i + 4 j (with
// --surface z is 0.5 i² − 0.25 j instead: a curved sheet); columns 0 and 1 are quads, column 2 is cut into two
// triangles per cell; region 1 is column 0, region 2 the rest; the three bottom edges are tagged 7.
// interop_write.py builds the same mesh on its own to check what the peers read.
#include <cstdio>
#include <string_view>

#include "quadify/mesh_io.hpp"

int main(int argc, char** argv) {
  bool binary = false, surface = false, known = argc >= 2;
  for (int a = 2; a < argc; ++a) {
    binary = binary || std::string_view(argv[a]) == "--binary";
    surface = surface || std::string_view(argv[a]) == "--surface";
    known = known && (std::string_view(argv[a]) == "--binary" || std::string_view(argv[a]) == "--surface");
  }
  if (!known) {
    std::fprintf(stderr, "usage: %s OUTPUT [--binary] [--surface]\n", argv[0]);
    return 2;
  }
  quadify::QuadMesh m;
  for (int j = 0; j <= 2; ++j) {
    for (int i = 0; i <= 3; ++i)
      m.vertices.emplace_back(1.5 * i + 0.25 * j, 0.75 * j - 0.125, surface ? 0.5 * i * i - 0.25 * j : 0);
  }
  auto v = [](int i, int j) { return static_cast<quadify::Index>(i + 4 * j); };
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      m.quads.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
      m.quad_regions.push_back(i == 0 ? 1 : 2);
    }
    m.triangles.push_back({v(2, j), v(3, j), v(3, j + 1)});
    m.triangles.push_back({v(2, j), v(3, j + 1), v(2, j + 1)});
    m.triangle_regions.insert(m.triangle_regions.end(), {2, 2});
  }
  for (int i = 0; i < 3; ++i) m.tagged_edges.push_back({v(i, 0), v(i + 1, 0), 7});
  const std::string error = quadify::io::write_mesh(argv[1], m, {.binary = binary});
  if (!error.empty()) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  return 0;
}
