// Writes the small generated seeds of the fuzz targets: make_seeds DIR writes DIR/<target>/<seed>. scripts/fuzz
// adds the files of tests/data to them. Each seed is a valid input (a run starts from what the parsers accept).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "fixtures.hpp"
#include "quadify/mesh_io.hpp"
#include "rpc.hpp"
#include "samples.hpp"

namespace {

namespace fs = std::filesystem;
using namespace quadify;

void write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A 3 x 2 grid of triangles with two regions and a tagged edge, written by our own writer in `extension`.
std::string written(const fs::path& scratch, const std::string& extension) {
  const TriMesh grid = testing::structured_grid(3, 2);
  QuadMesh mesh;
  mesh.vertices = grid.vertices;
  mesh.triangles = grid.triangles;
  for (size_t t = 0; t < grid.triangles.size(); ++t) mesh.triangle_regions.push_back(t < 6 ? 1 : 2);
  mesh.tagged_edges.push_back({0, 1, 5});
  const fs::path path = scratch / ("grid" + extension);
  const std::string error = io::write_mesh(path, mesh);
  if (!error.empty()) throw std::runtime_error(error);
  return read(path);
}

// A binary STL of two facets (a square and a facet that welds degenerate) whose header begins with "solid".
std::string binary_stl_sample() {
  std::string b = "solid binary, not ASCII";
  b.resize(80, ' ');
  auto put = [&](auto v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); };  // little-endian machines
  put(uint32_t{3});
  const float corners[3][9] = {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}, {1, 0, 0, 1, 0, 0, 0, 1, 0}};
  for (const auto& facet : corners) {
    for (float v : {0.0f, 0.0f, 1.0f}) put(v);
    for (float v : facet) put(v);
    put(uint16_t{0});
  }
  return b;
}

void mesh_seeds(const fs::path& out) {
  const fs::path scratch = out / ".scratch";
  fs::create_directories(scratch);
  write(out / "fuzz_msh", "msh41_ascii", io::testing::msh41_ascii_sample());
  write(out / "fuzz_msh", "msh41_binary", io::testing::msh41_binary_sample());
  write(out / "fuzz_msh", "msh22_ascii", io::testing::msh22_ascii_sample());
  write(out / "fuzz_msh", "msh22_binary", io::testing::msh22_binary_sample());
  write(out / "fuzz_msh", "grid_written", written(scratch, ".msh"));
  write(out / "fuzz_vtk", "binary_classic", io::testing::vtk_binary_sample(false));
  write(out / "fuzz_vtk", "binary_v5", io::testing::vtk_binary_sample(true));
  write(out / "fuzz_vtk", "grid_written", written(scratch, ".vtk"));
  write(out / "fuzz_vtk", "polydata",
        "# vtk DataFile Version 3.0\nstrip\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 1 1 0\n"
        "TRIANGLE_STRIPS 1 5\n4 0 1 2 3\nCELL_DATA 1\nSCALARS region int 1\nLOOKUP_TABLE default\n7\n");
  write(out / "fuzz_obj", "grid_written", written(scratch, ".obj"));
  write(out / "fuzz_obj", "quads_and_negative",
        "# quads\nv 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 4/1\nf -4 -2 -1\nl 1 2\n");
  write(out / "fuzz_off", "square", "OFF\n# a square\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  write(out / "fuzz_off", "quad_coloured",
        "COFF 4 1 4\n0 0 0 255 0 0\n1 0 0 0 0 0\n1 1 0 0 0 0\n0 1 0 0 0 0\n4 0 1 2 3 1 1 1\n");
  write(out / "fuzz_triangle", "square_1based",
        std::string("4 2 1 1\n1 0 0 0.5 1\n2 1 0 0.5 1\n3 1 1 0.5 1\n4 0 1 0.5 0\n") + '\0' +
            "2 3 1\n1 1 2 3 7\n2 1 3 4 8\n");
  write(out / "fuzz_triangle", "six_node_0based",
        std::string("# 3d\n3 3 0 0\n0 0 0 2\n1 1 0 2\n2 0 1 2\n") + '\0' + "1 6\n0 0 1 2 0 1 2\n");
  write(out / "fuzz_stl", "ascii_square",
        "solid square\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n"
        "  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 1 0\n"
        "   vertex 0 1 1e-12\n  endloop\n endfacet\nendsolid square\n");
  write(out / "fuzz_stl", "binary_solid_header", binary_stl_sample());
  fs::remove_all(scratch);
}

void csv_and_spec_seeds(const fs::path& out) {
  write(out / "fuzz_samples_csv", "header_comments", "x,y,dx,dy\n# a comment\n0,0,1,0\n\n1.5, 2 ,0,-1\r\n");
  write(out / "fuzz_samples_csv", "exponents", "1e3,-2E-3,+1,1e-300\n");
  const char* specs[] = {"uniform:30",
                         "circular:0,0",
                         "radial:1.5,-2",
                         "boundary",
                         "boundary:laplace",
                         "samples:field.csv",
                         "circular:2,1.5\n0 0\n4 0\n4 3\n0 3",
                         "radial:0,0\n-1e3 0\n1e3 1"};
  int i = 0;
  for (const char* spec : specs) write(out / "fuzz_field_spec", "spec" + std::to_string(i++), spec);
}

void request_seeds(const fs::path& out) {
  const fs::path dir = out / "fuzz_convert_request";
  TriMesh mesh = testing::perturbed_grid(3, 3, 0.2, 7);
  ConvertOptions options;
  auto add = [&](const std::string& name) { write(dir, name, wire::to_proto(mesh, options).SerializeAsString()); };
  add("greedy_boundary");
  options.pairing = PairingStrategy::kRepair;
  options.all_quad = true;
  options.smoothing_iterations = 2;
  add("repair_all_quad_smoothed");
  options = {};
  options.pairing = PairingStrategy::kOptimal;
  options.field.source = FieldSource::kBoundaryLaplace;
  options.smoothing = SmoothingMethod::kLaplacian;
  options.smoothing_iterations = 1;
  add("optimal_laplace");
  options = {};
  options.field.source = FieldSource::kSamples;
  options.field.samples.points = {{0, 0}, {3, 3}, {1.5, 0}};
  options.field.samples.directions = {{1, 0}, {1, 1}, {0, 1}};
  options.field.max_samples_per_cell = 1;
  options.field.max_grid_points_per_axis = 8;
  add("samples");
  options = {};
  options.field.source = FieldSource::kGrid;
  options.field.grid = testing::uniform_grid(30);
  options.field.averaging = Averaging::kPaper;
  options.weight = 1;
  add("grid_paper");
  options = {};
  mesh.regions.assign(mesh.triangles.size(), 1);
  for (size_t t = 0; t < mesh.regions.size() / 2; ++t) mesh.regions[t] = 2;
  mesh.tagged_edges = {{0, 1, 3}, {1, 2, 3}};
  add("regions_tagged_edges");
  // Issue 13's retriangulations, on the regions and tagged edges they must keep.
  options.retriangulate = Retriangulation::kFlip;
  add("flip_regions_tagged_edges");
  options.retriangulate = Retriangulation::kRemesh;
  add("remesh_regions_tagged_edges");
  options.field.source = FieldSource::kGrid;
  options.field.grid = testing::uniform_grid(30);
  options.pairing = PairingStrategy::kGreedy;
  add("remesh_grid_greedy");
  options = {};
  v1::ConvertRequest planar = wire::to_proto(testing::structured_grid(2, 1), options);
  v1::Mesh& m = *planar.mutable_mesh();
  m.set_dimension(3);
  m.clear_coordinates();
  for (const Point3& p : testing::structured_grid(2, 1).vertices) {
    m.add_coordinates(p.x());
    m.add_coordinates(p.y());
    m.add_coordinates(-4.5);
  }
  write(dir, "dimension3", planar.SerializeAsString());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds DIR\n";
    return 2;
  }
  try {
    mesh_seeds(argv[1]);
    csv_and_spec_seeds(argv[1]);
    request_seeds(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
