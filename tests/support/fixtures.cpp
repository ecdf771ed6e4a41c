#include "fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "quadify/quality.hpp"
#ifdef QUADIFY_TEST_HAVE_MESH_IO
#include "quadify/mesh_io.hpp"
#endif

namespace quadify::testing {
namespace {

// A uniform double in [0, 1) from mt19937's 32-bit output: the same on every standard library.
double unit(std::mt19937& rng) { return static_cast<double>(rng()) / 4294967296.0; }

Index node(int i, int j, int nx) { return static_cast<Index>(j * (nx + 1) + i); }

}  // namespace

TriMesh structured_grid(int nx, int ny, double cell) {
  TriMesh mesh;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.vertices.emplace_back(i * cell, j * cell, 0);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Index a = node(i, j, nx), b = node(i + 1, j, nx), c = node(i + 1, j + 1, nx), d = node(i, j + 1, nx);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  }
  return mesh;
}

QuadMesh structured_quads(int nx, int ny, double cell) {
  QuadMesh mesh;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.vertices.emplace_back(i * cell, j * cell, 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      mesh.quads.push_back({node(i, j, nx), node(i + 1, j, nx), node(i + 1, j + 1, nx), node(i, j + 1, nx)});
  return mesh;
}

TriMesh perturbed_grid(int nx, int ny, double amplitude, uint32_t seed) {
  std::mt19937 rng(seed);
  TriMesh mesh;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      Point2 p(i, j);
      if (i > 0 && i < nx && j > 0 && j < ny) p += amplitude * Point2(2 * unit(rng) - 1, 2 * unit(rng) - 1);
      mesh.vertices.emplace_back(p.x(), p.y(), 0);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Index a = node(i, j, nx), b = node(i + 1, j, nx), c = node(i + 1, j + 1, nx), d = node(i, j + 1, nx);
      if (unit(rng) < 0.5) {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      } else {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      }
    }
  }
  return mesh;
}

std::filesystem::path data_dir() { return QUADIFY_TEST_DATA_DIR; }

std::vector<NamedMesh> irregular_meshes() {
  std::vector<NamedMesh> meshes;
  meshes.push_back({"perturbed_12x9", perturbed_grid(12, 9, 0.2, 1)});
  meshes.push_back({"perturbed_20x20", perturbed_grid(20, 20, 0.2, 2)});
  meshes.push_back({"perturbed_7x31", perturbed_grid(7, 31, 0.22, 3)});
#ifdef QUADIFY_TEST_HAVE_MESH_IO
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(data_dir()))
    if (entry.path().extension() == ".msh") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    const io::ReadResult read = io::read_mesh(file);
    TriMesh tri;
    std::string error;
    if (read.ok && read.mesh.quads.empty() && io::to_tri_mesh(read.mesh, tri, error)) {
      meshes.push_back({file.filename().string(), std::move(tri)});
    }
  }
#endif
  return meshes;
}

DirectionGrid uniform_grid(double degrees) {
  const double r = degrees * M_PI / 180;
  DirectionGrid grid;
  grid.spec = {Point2(0, 0), Point2(1, 1), 2, 2};
  grid.directions.assign(4, Point2(std::cos(r), std::sin(r)));
  return grid;
}

DirectionField uniform_field(double degrees, Averaging averaging) {
  return DirectionField::from_grid(uniform_grid(degrees), averaging);
}

DirectionField circular_field(const Point2& centre, int n) {
  DirectionGrid grid;
  grid.spec = {Point2(0, 0), Point2(40.0 / (n - 1), 40.0 / (n - 1)), n, n};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Point2 p = grid.spec.origin + Point2(i * grid.spec.spacing.x(), j * grid.spec.spacing.y());
      const Point2 r = p - centre;
      grid.directions.push_back(r.norm() > 0 ? Point2(-r.y(), r.x()) : Point2(1, 0));
    }
  return DirectionField::from_grid(grid, Averaging::kCross);
}

double area(const TriMesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles)
    sum += triangle_signed_area(xy(mesh.vertices[t[0]]), xy(mesh.vertices[t[1]]), xy(mesh.vertices[t[2]]));
  return sum;
}

double area(const QuadMesh& mesh) {
  const auto& V = mesh.vertices;
  double sum = 0;
  for (const auto& q : mesh.quads)
    sum += triangle_signed_area(xy(V[q[0]]), xy(V[q[1]]), xy(V[q[2]])) +
           triangle_signed_area(xy(V[q[0]]), xy(V[q[2]]), xy(V[q[3]]));
  for (const auto& t : mesh.triangles) sum += triangle_signed_area(xy(V[t[0]]), xy(V[t[1]]), xy(V[t[2]]));
  return sum;
}

}  // namespace quadify::testing
