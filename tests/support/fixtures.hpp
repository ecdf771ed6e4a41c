// Meshes shared by every test suite: structured and perturbed grids, and the gmsh-made files in tests/data.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "quadify/field/direction_field.hpp"
#include "quadify/mesh.hpp"

namespace quadify::testing {

// nx × ny squares of side `cell`, each cut by the diagonal from its lower-left to its upper-right corner.
TriMesh structured_grid(int nx, int ny, double cell = 1.0);
// The same grid as quads.
QuadMesh structured_quads(int nx, int ny, double cell = 1.0);
// A grid with interior vertices moved by up to `amplitude` cells along each axis and each square cut by a
// random diagonal; deterministic for a seed on every machine. Below 0.25 no triangle can fold: a vertex and
// the opposite side move at most 2·√2·amplitude toward each other, less than the 1/√2 between them.
TriMesh perturbed_grid(int nx, int ny, double amplitude, uint32_t seed);

struct NamedMesh {
  std::string name;
  TriMesh mesh;
};
// Perturbed grids and every triangle mesh in tests/data (gmsh-made), for invariant tests.
std::vector<NamedMesh> irregular_meshes();
std::filesystem::path data_dir();

// A field at `degrees` everywhere (a 2 × 2 grid; points outside a grid read its nearest cell).
DirectionGrid uniform_grid(double degrees);
DirectionField uniform_field(double degrees, Averaging averaging = Averaging::kCross);
// A field turning about a centre: the direction at p is perpendicular to p − centre (an n × n grid over [0, 40]²).
DirectionField circular_field(const Point2& centre, int n = 16);

double area(const TriMesh& mesh);
double area(const QuadMesh& mesh);  // sum of the signed areas of all elements

}  // namespace quadify::testing
