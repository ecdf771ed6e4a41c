// Wavefront .obj and .off files written by hand from their descriptions.
#include <gtest/gtest.h>

#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

TEST(ReadObj, FaceCornerFormsAndNegativeIndices) {
  const ReadResult r = read_text("sample.obj", R"(# a square of two triangles and a quad beside it
mtllib none.mtl
o sample
v 0 0 0
v 1 0 0
v 1 1 0 1.0
vt 0 0
vn 0 0 1
v 0 1 0
f 1/1/1 2/1/1 3/1/1
f 1//1 3//1 4//1
v 2 0 0
v 2 1 0
g right
usemtl red
s off
f -5/1 -2/1 -1/1 -4/1
l 1 2
f 1 2 3 4 5
)");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.mesh.vertices.size(), 6u);
  EXPECT_EQ(r.mesh.vertices[5], Point3(2, 1, 0));
  EXPECT_EQ(r.mesh.triangles, (std::vector<std::array<Index, 3>>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(r.mesh.quads, (std::vector<std::array<Index, 4>>{{1, 4, 5, 2}}));
  EXPECT_TRUE(r.mesh.triangle_regions.empty());
  EXPECT_TRUE(has_note(r, "skipped 1 line records"));
  EXPECT_TRUE(has_note(r, "skipped 1 faces with more than 4 corners"));
}

TEST(ReadObj, TwoDimensionalVertices) {
  const ReadResult r = read_text("flat.obj", "v 0 0\nv 1 0\nv 0 1\nf 1 2 3\n");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.vertices[1], Point3(1, 0, 0));
}

TEST(ReadOff, CommentsColoursAndCountsOnTheHeaderLine) {
  const ReadResult r = read_text("sample.off", R"(OFF 5 3 0
# vertices
0 0 0
1 0 0   # trailing comment
1 1 0
0 1 0

2 0.5 0
3 0 1 2 255 0 0
4 0 1 2 3
5 0 1 4 2 3
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.vertices.size(), 4u);  // (2, 0.5) is used only by the skipped pentagon
  EXPECT_EQ(r.mesh.vertices[1], Point3(1, 0, 0));
  EXPECT_TRUE(has_note(r, "dropped 1 vertices"));
  EXPECT_EQ(r.mesh.triangles, (std::vector<std::array<Index, 3>>{{0, 1, 2}}));
  EXPECT_EQ(r.mesh.quads, (std::vector<std::array<Index, 4>>{{0, 1, 2, 3}}));
  EXPECT_TRUE(has_note(r, "skipped 1 faces with more than 4 corners"));
}

TEST(ReadOff, CountsOnTheirOwnLine) {
  const ReadResult r = read_text("sep.off", "OFF\n# c\n3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 2 1 0\n");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.triangles, (std::vector<std::array<Index, 3>>{{2, 1, 0}}));
}

}  // namespace
}  // namespace quadify::io::testing
