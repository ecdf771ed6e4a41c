// Gmsh .msh: the sample of samples.hpp in four encodings, and small files for the cases around it.
#include <gtest/gtest.h>

#include "samples.hpp"
#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

// What every encoding of the sample must give: node order kept, tags mapped to indices 0..5.
void expect_sample(const ReadResult& r) {
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.mesh.vertices.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(r.mesh.vertices[i], Point3(kX[i], kY[i], 0)) << "vertex " << i;
  }
  ASSERT_EQ(r.mesh.quads.size(), 1u);
  EXPECT_EQ(r.mesh.quads[0], (std::array<Index, 4>{0, 2, 4, 5}));
  ASSERT_EQ(r.mesh.triangles.size(), 2u);
  EXPECT_EQ(r.mesh.triangles[0], (std::array<Index, 3>{2, 1, 3}));
  EXPECT_EQ(r.mesh.triangles[1], (std::array<Index, 3>{2, 3, 4}));
  EXPECT_EQ(r.mesh.quad_regions, std::vector<int32_t>({3}));
  EXPECT_EQ(r.mesh.triangle_regions, std::vector<int32_t>({4, 4}));
  ASSERT_EQ(r.mesh.tagged_edges.size(), 2u);
  EXPECT_EQ(r.mesh.tagged_edges[0].v0, 0u);
  EXPECT_EQ(r.mesh.tagged_edges[0].v1, 2u);
  EXPECT_EQ(r.mesh.tagged_edges[1].v0, 2u);
  EXPECT_EQ(r.mesh.tagged_edges[1].v1, 1u);
  EXPECT_EQ(r.mesh.tagged_edges[0].tag, 7);
  EXPECT_EQ(r.mesh.tagged_edges[1].tag, 7);
  EXPECT_TRUE(has_note(r, "skipped 1 point elements")) << ::testing::PrintToString(r.notes);
}

TEST(ReadMsh, Version41Ascii) {
  const ReadResult r = read_text("sample.msh", msh41_ascii_sample());
  expect_sample(r);
  EXPECT_EQ(r.region_names.at(3), "plate");
  EXPECT_EQ(r.region_names.at(4), "flange part");
  EXPECT_EQ(r.edge_tag_names.at(7), "wall");
}

TEST(ReadMsh, Version41Binary) { expect_sample(read_text("sample.msh", msh41_binary_sample())); }

TEST(ReadMsh, Version22Ascii) {
  const ReadResult r = read_text("sample.msh", msh22_ascii_sample());
  expect_sample(r);
  EXPECT_EQ(r.region_names.at(3), "plate");
}

TEST(ReadMsh, Version22Binary) { expect_sample(read_text("sample.msh", msh22_binary_sample())); }

TEST(ReadMsh, CrlfLineEndingsAndUnknownSections) {
  std::string text = msh41_ascii_sample();
  text.insert(text.find("$Nodes"),
              "$NodeData\n1\n\"temperature\"\n0\n$EndNodeData\n$Comments\nanything $Nodes\n$EndComments\n");
  std::string crlf;
  for (char c : text) c == '\n' ? crlf += "\r\n" : crlf += c;
  expect_sample(read_text("crlf.msh", crlf));
}

TEST(ReadMsh, WithoutPhysicalGroupsThereAreNoRegions) {
  // 4.1 without $Entities: elements are read, lines become skipped elements, no regions.
  const ReadResult r = read_text("plain.msh", R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Nodes
1 3 1 3
2 1 0 3
1
2
3
0 0 0
1 0 0
0 1 0
$EndNodes
$Elements
2 2 1 2
1 1 1 1
1 1 2
2 1 2 1
2 1 2 3
$EndElements
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.triangles.size(), 1u);
  EXPECT_TRUE(r.mesh.triangle_regions.empty());
  EXPECT_TRUE(r.mesh.tagged_edges.empty());
  EXPECT_TRUE(has_note(r, "skipped 1 line elements outside physical lines"));
}

TEST(ReadMsh, ParametricNodesAndSparseTags) {
  // A node block with parametric coordinates (u, v on a surface) and tags far apart.
  const ReadResult r = read_text("param.msh", R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Nodes
1 3 5 9000000000
2 1 1 3
5
700
9000000000
0 0 0 0.1 0.2
3 0 0 0.3 0.4
0 4 0 0.5 0.6
$EndNodes
$Elements
1 1 1 1
2 1 2 1
1 9000000000 5 700
$EndElements
)");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.mesh.vertices.size(), 3u);
  EXPECT_EQ(r.mesh.vertices[1], Point3(3, 0, 0));
  EXPECT_EQ(r.mesh.triangles[0], (std::array<Index, 3>{2, 0, 1}));
}

TEST(ReadMsh, SecondOrderAndVolumeElementsAreSkippedAndCounted) {
  const ReadResult r = read_text("mixed.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
7
1 0 0 0
2 1 0 0
3 0 1 0
4 0.5 0 0
5 0.5 0.5 0
6 0 0.5 0
7 0 0 0
$EndNodes
$Elements
4
1 2 2 0 1 1 2 3
2 9 2 0 1 1 2 3 4 5 6
3 9 2 0 1 1 2 3 4 5 6
4 4 2 0 1 1 2 3 7
$EndElements
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.triangles.size(), 1u);
  EXPECT_EQ(r.mesh.vertices.size(), 3u);  // the midside nodes and node 7 are used only by skipped elements
  EXPECT_TRUE(has_note(r, "skipped 2 second-order triangles"));
  EXPECT_TRUE(has_note(r, "skipped 1 tetrahedra"));
  EXPECT_TRUE(has_note(r, "dropped 4 vertices"));
}

TEST(ReadMsh, PlanarMeshOffTheXyPlaneIsAccepted) {
  const ReadResult r = read_text("lifted.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
3
1 0 0 2.5
2 1 0 2.5
3 0 1 2.5
$EndNodes
$Elements
1
1 2 2 0 1 1 2 3
$EndElements
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.vertices[2], Point3(0, 1, 2.5));
  EXPECT_TRUE(has_note(r, "z = 2.5"));
}

}  // namespace
}  // namespace quadify::io::testing
