// Triangle's .node/.ele pair written by hand from https://www.cs.cmu.edu/~quake/triangle.node.html and .ele.html.
#include <gtest/gtest.h>

#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

TEST(ReadTriangle, OneBasedWithAttributesAndMarkersFromEitherName) {
  write_file("square.node", R"(# unit square and its centre
5 2 1 1
1 0 0 7.5 1
2 1 0 7.5 1
3 1 1 7.5 1
4 0 1 7.5 1
5 0.5 0.5 7.5 0
)");
  write_file("square.ele", R"(4 3 1
1 1 2 5 10
2 2 3 5 10
3 3 4 5 20   # upper half
4 4 1 5 20
)");
  for (const char* name : {"square.node", "square.ele"}) {
    const ReadResult r = read_mesh(test_dir() / name);
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.mesh.vertices.size(), 5u);
    EXPECT_EQ(r.mesh.vertices[4], Point3(0.5, 0.5, 0));
    EXPECT_EQ(r.mesh.triangles, (std::vector<std::array<Index, 3>>{{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}));
    EXPECT_EQ(r.mesh.triangle_regions, std::vector<int32_t>({10, 10, 20, 20}));
  }
}

TEST(ReadTriangle, ZeroBasedSixNodeTrianglesWithoutAttributes) {
  write_file("q.node", "6 2 0 0\n0 0 0\n1 2 0\n2 0 2\n3 1 0\n4 1 1\n5 0 1\n");
  write_file("q.ele", "1 6 0\n0 0 1 2 4 5 3\n");
  const ReadResult r = read_mesh(test_dir() / "q.ele");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.triangles, (std::vector<std::array<Index, 3>>{{0, 1, 2}}));
  EXPECT_TRUE(r.mesh.triangle_regions.empty());
  EXPECT_EQ(r.mesh.vertices.size(), 3u);  // the midpoints are dropped
  EXPECT_TRUE(has_note(r, "6-node"));
}

}  // namespace
}  // namespace quadify::io::testing
