// Writes a perturbed-grid triangle mesh of about N triangles, for the end-to-end benchmarks.
// Usage: make_mesh N OUTPUT.msh
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fixtures.hpp"
#include "quadify/mesh_io.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_mesh TRIANGLES OUTPUT\n");
    return 2;
  }
  const int side = static_cast<int>(std::lround(std::sqrt(std::atof(argv[1]) / 2)));
  const quadify::TriMesh tri = quadify::testing::perturbed_grid(side, side, 0.2, 1);
  quadify::QuadMesh mesh;
  mesh.vertices = tri.vertices;
  mesh.triangles = tri.triangles;
  if (const std::string error = quadify::io::write_mesh(argv[2], mesh); !error.empty()) {
    std::fprintf(stderr, "make_mesh: %s\n", error.c_str());
    return 1;
  }
  std::printf("%zu triangles, %zu vertices\n", mesh.triangles.size(), mesh.vertices.size());
  return 0;
}
