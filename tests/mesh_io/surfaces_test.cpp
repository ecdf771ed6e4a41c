// Meshes in space: every reader keeps z and every writer writes it; a mesh of one z stays planar; the gmsh-made
// surface meshes of tests/data/surfaces read as the surfaces they are.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

// Three faces of the unit cube around the corner (1, 1, 1), as 6 triangles on 7 vertices.
const double kCorner[7][3] = {{1, 1, 1}, {0, 1, 1}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const int kFaces[6][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}, {0, 5, 6}, {0, 6, 1}};

std::string corner_in(const std::string& format) {
  std::string s;
  auto point = [&](int i) {
    return std::to_string(kCorner[i][0]) + " " + std::to_string(kCorner[i][1]) + " " + std::to_string(kCorner[i][2]);
  };
  if (format == "obj") {
    for (int i = 0; i < 7; ++i) s += "v " + point(i) + "\n";
    for (const auto& f : kFaces)
      s += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  } else if (format == "off") {
    s = "OFF\n7 6 0\n";
    for (int i = 0; i < 7; ++i) s += point(i) + "\n";
    for (const auto& f : kFaces)
      s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  } else if (format == "vtk") {
    s = "# vtk DataFile Version 4.2\ncorner\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 7 double\n";
    for (int i = 0; i < 7; ++i) s += point(i) + "\n";
    s += "CELLS 6 24\n";
    for (const auto& f : kFaces)
      s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
    s += "CELL_TYPES 6\n5\n5\n5\n5\n5\n5\n";
  } else {  // msh 4.1
    s = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 7 1 7\n2 1 0 7\n1\n2\n3\n4\n5\n6\n7\n";
    for (int i = 0; i < 7; ++i) s += point(i) + "\n";
    s += "$EndNodes\n$Elements\n1 6 1 6\n2 1 2 6\n";
    int tag = 1;
    for (const auto& f : kFaces)
      s += std::to_string(tag++) + " " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
           std::to_string(f[2] + 1) + "\n";
    s += "$EndElements\n";
  }
  return s;
}

void expect_corner(const ReadResult& r) {
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.dimension, 3);
  ASSERT_EQ(r.mesh.vertices.size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(r.mesh.vertices[i], Point3(kCorner[i][0], kCorner[i][1], kCorner[i][2]));
  ASSERT_EQ(r.mesh.triangles.size(), 6u);
  for (int t = 0; t < 6; ++t) {
    EXPECT_EQ(r.mesh.triangles[t],
              (std::array<Index, 3>{Index(kFaces[t][0]), Index(kFaces[t][1]), Index(kFaces[t][2])}));
  }
}

TEST(Surfaces, EveryReaderKeepsZ) {
  for (const char* format : {"msh", "vtk", "obj", "off"}) {
    SCOPED_TRACE(format);
    expect_corner(read_text(std::string("corner.") + format, corner_in(format)));
  }
}

TEST(Surfaces, EveryWriterWritesZ) {
  QuadMesh m;
  for (const auto& p : kCorner) m.vertices.emplace_back(p[0], p[1], p[2]);
  for (const auto& f : kFaces) m.triangles.push_back({Index(f[0]), Index(f[1]), Index(f[2])});
  for (const char* name : {"out.msh", "out.vtk", "out.obj"}) {
    SCOPED_TRACE(name);
    ASSERT_EQ(write_mesh(test_dir() / name, m), "");
    expect_corner(read_mesh(test_dir() / name));
  }
}

TEST(Surfaces, OneZIsPlanarAndMadeExact) {
  std::string text = "v 0 0 2.5\nv 1 0 2.5000000000001\nv 0 1 2.4999999999999\nf 1 2 3\n";  // within 1e-12
  ReadResult r = read_text("plane.obj", text);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.dimension, 2);
  for (const auto& p : r.mesh.vertices) EXPECT_EQ(p.z(), 2.5);
  EXPECT_TRUE(has_note(r, "the mesh lies in the plane z = 2.5"));
  r = read_text("tilted.obj", "v 0 0 2.5\nv 1 0 2.5\nv 0 1 2.5000001\nf 1 2 3\n");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.dimension, 3);
  EXPECT_EQ(r.mesh.vertices[2].z(), 2.5000001);
}

double area(const QuadMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    a += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  }
  return a;
}

// The gmsh-made meshes (scripts/make-surface-meshes): 3D, about 1000 triangles, and the area of the surface they
// approximate (inscribed triangles: a little under the curved area, exact on the flat sheets).
TEST(Surfaces, TestMeshesOfTestsDataSurfaces) {
  const auto dir = std::filesystem::path(QUADIFY_TEST_DATA_DIR) / "surfaces";
  const std::pair<const char*, double> expected[] = {{"cylinder_patch", M_PI},
                                                     {"sphere_cap", 2 * M_PI * (1 - std::sqrt(0.5))},
                                                     {"saddle", 0},
                                                     {"bent_sheet", 2},
                                                     {"hood", 0}};
  for (const auto& [name, exact_area] : expected) {
    SCOPED_TRACE(name);
    const ReadResult r = read_mesh(dir / (std::string(name) + ".msh"));
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.dimension, 3);
    EXPECT_GT(r.mesh.triangles.size(), 900u);
    EXPECT_LT(r.mesh.triangles.size(), 1300u);
    EXPECT_TRUE(r.mesh.quads.empty());
    EXPECT_FALSE(r.mesh.tagged_edges.empty());  // the boundary, physical line 1
    if (exact_area > 0) {
      EXPECT_LE(area(r.mesh), exact_area * (1 + 1e-12));
      EXPECT_GT(area(r.mesh), exact_area * 0.99);
    }
  }
}

}  // namespace
}  // namespace quadify::io::testing
