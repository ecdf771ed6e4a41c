// VTK legacy: the sample of samples.hpp in the classic and the version-5 cell layout, ASCII and binary.
#include <gtest/gtest.h>

#include "samples.hpp"
#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

void expect_sample(const ReadResult& r) {
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.mesh.vertices.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r.mesh.vertices[i], Point3(kX[i], kY[i], 0)) << "vertex " << i;
  ASSERT_EQ(r.mesh.quads.size(), 1u);
  EXPECT_EQ(r.mesh.quads[0], (std::array<Index, 4>{0, 2, 4, 5}));
  ASSERT_EQ(r.mesh.triangles.size(), 2u);
  EXPECT_EQ(r.mesh.triangles[0], (std::array<Index, 3>{2, 1, 3}));
  EXPECT_EQ(r.mesh.triangles[1], (std::array<Index, 3>{2, 3, 4}));
  EXPECT_EQ(r.mesh.quad_regions, std::vector<int32_t>({3}));
  EXPECT_EQ(r.mesh.triangle_regions, std::vector<int32_t>({4, 4}));
  EXPECT_TRUE(has_note(r, "skipped 1 line cells")) << ::testing::PrintToString(r.notes);
  EXPECT_TRUE(has_note(r, "skipped 1 vertex cells"));
}

TEST(ReadVtk, ClassicAscii) {
  expect_sample(read_text("sample.vtk", R"(# vtk DataFile Version 4.2
sample
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 6 float
0 0 0 2 0 0 1 0 0
2 1 0 1 1 0 0 1 0
CELLS 5 18
4 0 2 4 5
3 2 1 3
3 2 3 4
2 0 2
1 3
CELL_TYPES 5
9
5
5
3
1
CELL_DATA 5
SCALARS weight float 1
LOOKUP_TABLE default
0.5 0.5 0.5 0.5 0.5
SCALARS region int 1
LOOKUP_TABLE default
3 4 4 7 0
POINT_DATA 6
VECTORS velocity double
0 0 0 1 1 1 2 2 2 3 3 3 4 4 4 5 5 5
)"));
}

TEST(ReadVtk, Version5Ascii) {
  const ReadResult r = read_text("sample.vtk", R"(# vtk DataFile Version 5.1
sample
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 6 double
0 0 0 2 0 0 1 0 0 2 1 0 1 1 0 0 1 0
METADATA
INFORMATION 0

CELLS 6 13
OFFSETS vtktypeint64
0 4 7 10 12 13
CONNECTIVITY vtktypeint64
0 2 4 5 2 1 3 2 3 4 0 2 3
CELL_TYPES 5
9 5 5 3 1
CELL_DATA 5
FIELD FieldData 2
weight 1 5 double
0.5 0.5 0.5 0.5 0.5
CellEntityIds 1 5 int
3 4 4 7 0
)");
  expect_sample(r);
  EXPECT_TRUE(has_note(r, "CellEntityIds"));
}

TEST(ReadVtk, ClassicBinary) { expect_sample(read_text("sample.vtk", vtk_binary_sample(false))); }
TEST(ReadVtk, Version5Binary) { expect_sample(read_text("sample.vtk", vtk_binary_sample(true))); }

TEST(ReadVtk, PolydataPolygonsAndStrips) {
  // Cell data order is vertices, lines, polygons, strips; the only int array gives the regions.
  const ReadResult r = read_text("poly.vtk", R"(# vtk DataFile Version 3.0
poly
ASCII
DATASET POLYDATA
POINTS 6 double
0 0 0 2 0 0 1 0 0 2 1 0 1 1 0 0 1 0
VERTICES 1 2
1 3
POLYGONS 2 9
4 0 2 4 5
3 2 1 3
TRIANGLE_STRIPS 1 4
3 2 3 4
CELL_DATA 4
SCALARS weight double
LOOKUP_TABLE default
1 1 1 1
SCALARS id int 1
LOOKUP_TABLE default
0 3 4 5
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.quads, (std::vector<std::array<Index, 4>>{{0, 2, 4, 5}}));
  EXPECT_EQ(r.mesh.triangles, (std::vector<std::array<Index, 3>>{{2, 1, 3}, {2, 3, 4}}));
  EXPECT_EQ(r.mesh.quad_regions, std::vector<int32_t>({3}));
  EXPECT_EQ(r.mesh.triangle_regions, std::vector<int32_t>({4, 5}));
  EXPECT_TRUE(has_note(r, "skipped 1 vertex cells"));
}

TEST(ReadVtk, StripTrianglesKeepOneOrientation) {
  const ReadResult r = read_text("strip.vtk", R"(# vtk DataFile Version 3.0
strip
ASCII
DATASET POLYDATA
POINTS 5 double
0 0 0  0 1 0  1 0 0  1 1 0  2 0 0
TRIANGLE_STRIPS 1 6
5 0 1 2 3 4
)");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.mesh.triangles.size(), 3u);  // n - 2
  const auto& V = r.mesh.vertices;
  for (const auto& t : r.mesh.triangles)
    EXPECT_LT(signed_area(xy(V[t[0]]), xy(V[t[1]]), xy(V[t[2]])), 0);  // as (0,1,2)
}

TEST(ReadVtk, NamedRegionArrayWinsOverOthers) {
  const ReadResult r = read_text("named.vtk", R"(# vtk DataFile Version 4.2
x
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 3 double
0 0 0 1 0 0 0 1 0
CELLS 1 4
3 0 1 2
CELL_TYPES 1
5
CELL_DATA 1
SCALARS CellEntityIds int 1
LOOKUP_TABLE default
8
SCALARS region double 1
LOOKUP_TABLE default
6
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.triangle_regions, std::vector<int32_t>({6}));
}

TEST(ReadVtk, PixelCornersAreReorderedIntoACycle) {
  const ReadResult r = read_text("pixel.vtk", R"(# vtk DataFile Version 4.2
x
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 4 double
0 0 0 1 0 0 0 1 0 1 1 0
CELLS 1 5
4 0 1 2 3
CELL_TYPES 1
8
)");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.quads, (std::vector<std::array<Index, 4>>{{0, 1, 3, 2}}));
  EXPECT_TRUE(r.mesh.quad_regions.empty());
}

}  // namespace
}  // namespace quadify::io::testing
