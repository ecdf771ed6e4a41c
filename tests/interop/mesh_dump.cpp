// Reads a mesh with quadify_mesh_io and prints it as plain text for the interop scripts:
//   dimension D / vertices N / x y z ... / triangles N regions R / a b c [region] ... / quads N regions R / ... /
//   tagged_edges N / a b tag ... / notes N / text ... / arrays N / name vertex|triangle components rows / values ...
// On a read error it prints "error <message>" and exits 1.
#include <cstdio>

#include "quadify/mesh_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MESH\n", argv[0]);
    return 2;
  }
  const quadify::io::ReadResult read = quadify::io::read_mesh(argv[1]);
  if (!read.ok) {
    std::printf("error %s\n", read.error.c_str());
    return 1;
  }
  const quadify::QuadMesh& m = read.mesh;
  const bool regions = !m.triangle_regions.empty() || !m.quad_regions.empty();
  std::printf("dimension %d\n", read.dimension);
  std::printf("vertices %zu\n", m.vertices.size());
  for (const auto& p : m.vertices) std::printf("%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
  std::printf("triangles %zu regions %d\n", m.triangles.size(), regions ? 1 : 0);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    std::printf("%u %u %u %d\n", m.triangles[t][0], m.triangles[t][1], m.triangles[t][2],
                regions ? m.triangle_regions[t] : 0);
  }
  std::printf("quads %zu regions %d\n", m.quads.size(), regions ? 1 : 0);
  for (size_t q = 0; q < m.quads.size(); ++q) {
    std::printf("%u %u %u %u %d\n", m.quads[q][0], m.quads[q][1], m.quads[q][2], m.quads[q][3],
                regions ? m.quad_regions[q] : 0);
  }
  std::printf("tagged_edges %zu\n", m.tagged_edges.size());
  for (const auto& e : m.tagged_edges) std::printf("%u %u %d\n", e.v0, e.v1, e.tag);
  std::printf("notes %zu\n", read.notes.size());
  for (const auto& note : read.notes) std::printf("%s\n", note.c_str());
  std::printf("arrays %zu\n", read.data_arrays.size());
  for (const auto& a : read.data_arrays) {
    const size_t rows = a.values.size() / static_cast<size_t>(a.components);
    std::printf("%s %s %d %zu\n", a.name.c_str(),
                a.location == quadify::io::DataLocation::kVertex ? "vertex" : "triangle", a.components, rows);
    for (size_t r = 0; r < rows; ++r) {
      for (int k = 0; k < a.components; ++k) std::printf(k ? " %.17g" : "%.17g", a.values[r * a.components + k]);
      std::printf("\n");
    }
  }
  return 0;
}
