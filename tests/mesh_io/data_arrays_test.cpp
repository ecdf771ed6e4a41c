// Data arrays (analysis results) read with the mesh: VTK POINT_DATA / CELL_DATA and .msh $NodeData /
// $ElementData, in mesh order; files written by hand, values checked against the hand-made rows.
#include <gtest/gtest.h>

#include <cmath>

#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

const DataArray* find(const ReadResult& r, const std::string& name) {
  for (const auto& a : r.data_arrays) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

// Points 0-4 (point 4 used by no face, so dropped), cells: a triangle strip of 2 triangles (cell 0), a line
// (cell 1, skipped), a triangle (cell 2).
constexpr const char* kVtk = R"(# vtk DataFile Version 3.0
arrays
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 double
0 0 0  1 0 0  0 1 0  1 1 0  9 9 0
CELLS 3 12
4 0 1 2 3
2 0 1
3 1 3 2
CELL_TYPES 3
6 3 5
POINT_DATA 5
SCALARS temperature float
LOOKUP_TABLE default
10 11 12 13 14
VECTORS velocity double
1 0 0  0 1 0  0 0 1  1 1 1  7 7 7
CELL_DATA 3
TENSORS stress double
1 0 0 0 2 0 0 0 3
9 9 9 9 9 9 9 9 9
4 0 0 0 5 0 0 0 6
FIELD results 2
pair 2 3 double
0.5 1.5  8 8  2.5 3.5
region 1 3 int
7 8 9
)";

TEST(DataArrays, VtkPointAndCellArraysInMeshOrder) {
  const ReadResult r = read_text("arrays.vtk", kVtk);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.mesh.vertices.size(), 4u);   // point 4 dropped
  ASSERT_EQ(r.mesh.triangles.size(), 3u);  // the strip's two, then cell 2
  const DataArray* t = find(r, "temperature");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->location, DataLocation::kVertex);
  EXPECT_EQ(t->kind, DataKind::kScalars);
  EXPECT_EQ(t->values, (std::vector<double>{10, 11, 12, 13}));  // point 4's row went with it
  const DataArray* v = find(r, "velocity");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->kind, DataKind::kVectors);
  EXPECT_EQ(v->components, 3);
  EXPECT_EQ(v->values, (std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1}));
  const DataArray* s = find(r, "stress");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->location, DataLocation::kTriangle);
  EXPECT_EQ(s->kind, DataKind::kTensor);
  ASSERT_EQ(s->values.size(), 27u);
  // Triangles 0 and 1 come from cell 0 (the strip), triangle 2 from cell 2; the line's row is left out.
  for (int k = 0; k < 9; ++k) {
    EXPECT_EQ(s->values[k], s->values[9 + k]);
    EXPECT_EQ(s->values[18 + k], (std::vector<double>{4, 0, 0, 0, 5, 0, 0, 0, 6})[k]);
  }
  EXPECT_EQ(s->values[0], 1);
  const DataArray* pair = find(r, "pair");
  ASSERT_NE(pair, nullptr);
  EXPECT_EQ(pair->kind, DataKind::kField);
  EXPECT_EQ(pair->values, (std::vector<double>{0.5, 1.5, 0.5, 1.5, 2.5, 3.5}));
  EXPECT_EQ(r.mesh.triangle_regions, (std::vector<int32_t>{7, 7, 9}));  // an integer cell array is still regions
}

TEST(DataArrays, VtkRowErrorsNameTheArrayAndTheRow) {
  std::string text = kVtk;
  text.replace(text.find("2.5 3.5"), 3, "abc");
  ReadResult r = read_text("nan.vtk", text);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("nan.vtk:26: expected a data value (a finite number), found \"abc\" (array \"pair\", row 2)"),
            std::string::npos)
      << r.error;
  text = kVtk;
  text.replace(text.find("10 11 12 13 14"), 14, "10 11 12");
  r = read_text("short.vtk", text);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("(array \"temperature\", row 3)"), std::string::npos) << r.error;
}

// Nodes tagged 10, 20, 30, 40 (a unit square), triangles tagged 100 and 200. $NodeData covers three nodes,
// $ElementData both triangles, twice (time steps 0 and 1: the last is kept).
std::string msh_with_data(const std::string& node_rows = "3\n10 1.5\n30 3.5\n40 4.5\n") {
  return "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
         "$Nodes\n1 4 10 40\n2 1 0 4\n10\n20\n30\n40\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n$EndNodes\n"
         "$Elements\n1 2 100 200\n2 1 2 2\n100 10 20 30\n200 10 30 40\n$EndElements\n"
         "$NodeData\n1\n\"pressure\"\n1\n0.0\n3\n0\n1\n" +
         node_rows +
         "$EndNodeData\n"
         "$ElementData\n1\n\"flux\"\n1\n0.0\n3\n0\n3\n2\n200 0 1 0\n100 1 0 0\n$EndElementData\n"
         "$ElementData\n1\n\"flux\"\n1\n1.0\n3\n1\n3\n2\n100 2 0 0\n200 0 2 0\n$EndElementData\n";
}

TEST(DataArrays, MshNodeAndElementDataByTag) {
  const ReadResult r = read_text("data.msh", msh_with_data());
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.data_arrays.size(), 2u);
  const DataArray* p = find(r, "pressure");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->location, DataLocation::kVertex);
  ASSERT_EQ(p->values.size(), 4u);
  EXPECT_EQ(p->values[0], 1.5);
  EXPECT_TRUE(std::isnan(p->values[1]));  // node 20 has no row
  EXPECT_EQ(p->values[2], 3.5);
  EXPECT_EQ(p->values[3], 4.5);
  EXPECT_TRUE(has_note(r, "data array \"pressure\": 1 of 4 vertices have no value in the file (NaN)"));
  const DataArray* f = find(r, "flux");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->location, DataLocation::kTriangle);
  EXPECT_EQ(f->kind, DataKind::kVectors);
  EXPECT_EQ(f->values, (std::vector<double>{2, 0, 0, 0, 2, 0}));  // time step 1, rows by element tag
}

TEST(DataArrays, MshBinaryRowsAreAnIntTagAndDoubles) {
  Bytes b;
  b.text("$MeshFormat\n4.1 1 8\n").i32(1).text("\n$EndMeshFormat\n$Nodes\n");
  b.u64(1).u64(3).u64(1).u64(3).i32(2).i32(1).i32(0).u64(3).u64(1).u64(2).u64(3);
  for (double v : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) b.f64(v);
  b.text("\n$EndNodes\n$Elements\n").u64(1).u64(1).u64(7).u64(7).i32(2).i32(1).i32(2).u64(1);
  b.u64(7).u64(1).u64(2).u64(3).text("\n$EndElements\n");
  b.text("$NodeData\n1\n\"h\"\n1\n0\n3\n0\n1\n3\n").i32(3).f64(0.25).i32(1).f64(-1).i32(2).f64(1e300);
  b.text("\n$EndNodeData\n");
  const ReadResult r = read_text("binary.msh", b.str());
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.data_arrays.size(), 1u);
  EXPECT_EQ(r.data_arrays[0].values, (std::vector<double>{-1, 1e300, 0.25}));
}

TEST(DataArrays, MshErrorsNameTheArrayAndTheRow) {
  ReadResult r = read_text("tag.msh", msh_with_data("2\n10 1.5\n99 2\n"));
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("tag.msh:32: node tag 99, which is not in $Nodes (array \"pressure\", row 1)"),
            std::string::npos)
      << r.error;
  r = read_text("value.msh", msh_with_data("2\n10 1.5\n20 x\n"));
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("expected a value (a finite number), found \"x\" (array \"pressure\", row 1)"),
            std::string::npos)
      << r.error;
  r = read_text("count.msh", msh_with_data("3\n10 1.5\n20 2\n$EndNodeData\n"));
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("(array \"pressure\", row 2)"), std::string::npos) << r.error;
  std::string zero = msh_with_data();
  zero.replace(zero.find("0\n1\n3\n10 1.5"), 12, "0\n0\n3\n10 1.5");
  r = read_text("components.msh", zero);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("array \"pressure\": expected 1 to 9 components, found 0"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace quadify::io::testing
