// The module's entry points: format from the extension, read errors that are not about content, to_tri_mesh.
#include <gtest/gtest.h>

#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

TEST(FormatFromPath, ByExtensionIgnoringCase) {
  EXPECT_EQ(format_from_path("a/b.msh"), MeshFormat::kMsh);
  EXPECT_EQ(format_from_path("B.MSH"), MeshFormat::kMsh);
  EXPECT_EQ(format_from_path("x.vtk"), MeshFormat::kVtk);
  EXPECT_EQ(format_from_path("x.Obj"), MeshFormat::kObj);
  EXPECT_EQ(format_from_path("x.off"), MeshFormat::kOff);
  EXPECT_EQ(format_from_path("x.node"), MeshFormat::kTriangle);
  EXPECT_EQ(format_from_path("x.1.ele"), MeshFormat::kTriangle);
  EXPECT_EQ(format_from_path("x.STL"), MeshFormat::kStl);
  EXPECT_EQ(format_from_path("x.ply"), std::nullopt);
  EXPECT_EQ(format_from_path("msh"), std::nullopt);
}

TEST(ReadMesh, UnknownExtensionAndMissingFile) {
  ReadResult r = read_mesh("mesh.ply");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "mesh.ply: unknown mesh format (expected .msh, .vtk, .obj, .off, .stl, .node or .ele)");
  r = read_mesh(test_dir() / "absent.msh");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("absent.msh: no such file"), std::string::npos) << r.error;
  r = read_mesh(test_dir());
  EXPECT_FALSE(r.ok);
}

TEST(ReadMesh, TriangleNumberingKeepsTheFileOrder) {
  const ReadResult r = read_text("x.obj", "v 0 0 0\nv 5 0 0\nv 0 5 0\nv 9 9 9\nf 3 1 2\n");
  ASSERT_TRUE(r.ok) << r.error;  // vertex 4 is off the plane but unused: dropped, not an error
  ASSERT_EQ(r.mesh.vertices.size(), 3u);
  EXPECT_EQ(r.mesh.triangles[0], (std::array<Index, 3>{2, 0, 1}));
  EXPECT_TRUE(has_note(r, "dropped 1 vertices"));
}

TEST(ToTriMesh, CopiesTrianglesRegionsAndTaggedEdges) {
  QuadMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  m.triangle_regions = {4};
  m.tagged_edges = {{0, 1, 2}};
  TriMesh tri;
  std::string error = "stale";
  ASSERT_TRUE(to_tri_mesh(m, tri, error));
  EXPECT_EQ(error, "");
  EXPECT_EQ(tri.vertices, m.vertices);
  EXPECT_EQ(tri.triangles, m.triangles);
  EXPECT_EQ(tri.regions, std::vector<int32_t>({4}));
  ASSERT_EQ(tri.tagged_edges.size(), 1u);
  EXPECT_EQ(tri.tagged_edges[0].tag, 2);
}

TEST(ToTriMesh, RefusesQuads) {
  QuadMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.quads = {{0, 1, 2, 3}};
  TriMesh tri;
  std::string error;
  EXPECT_FALSE(to_tri_mesh(m, tri, error));
  EXPECT_EQ(error, "the mesh has 1 quads; conversion takes triangles only");
}

}  // namespace
}  // namespace quadify::io::testing
