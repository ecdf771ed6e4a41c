#include "samples.hpp"

#include "test_files.hpp"

namespace quadify::io::testing {

const double kX[] = {0, 2, 1, 2, 1, 0};
const double kY[] = {0, 0, 0, 1, 1, 1};

namespace {
const int kConnectivity[] = {0, 2, 4, 5, 2, 1, 3, 2, 3, 4, 0, 2, 3};
const int kOffsets[] = {0, 4, 7, 10, 12, 13};
const int kTypes[] = {9, 5, 5, 3, 1};
const int kRegions[] = {3, 4, 4, 7, 0};
}  // namespace

std::string msh41_ascii_sample() {
  return R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
3
1 7 "wall"
2 3 "plate"
2 4 "flange part"
$EndPhysicalNames
$Entities
1 1 2 0
1 0 0 0 0
1 0 0 0 2 0 0 1 7 2 1 -1
1 0 0 0 1 1 0 1 3 0
2 1 0 0 2 1 0 1 4 0
$EndEntities
$Nodes
2 6 10 60
0 1 0 1
10
0 0 0
2 1 0 5
20
30
40
50
60
2 0 0
1 0 0
2 1 0
1 1 0
0 1 0
$EndNodes
$Elements
4 6 1 6
0 1 15 1
1 10
1 1 1 2
2 10 30
3 30 20
2 1 3 1
4 10 30 50 60
2 2 2 2
5 30 20 40
6 30 40 50
$EndElements
)";
}

std::string msh22_ascii_sample() {
  return R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
1
2 3 "plate"
$EndPhysicalNames
$Nodes
6
10 0 0 0
20 2 0 0
30 1 0 0
40 2 1 0
50 1 1 0
60 0 1 0
$EndNodes
$Elements
6
1 15 2 0 1 10
2 1 2 7 1 10 30
3 1 2 7 1 30 20
4 3 2 3 1 10 30 50 60
5 2 2 4 2 30 20 40
6 2 2 4 2 30 40 50
$EndElements
)";
}

std::string msh41_binary_sample() {
  Bytes b;
  b.text("$MeshFormat\n4.1 1 8\n").i32(1).text("\n$EndMeshFormat\n");
  b.text("$Entities\n").u64(1).u64(1).u64(2).u64(0);
  b.i32(1).f64(0).f64(0).f64(0).u64(0);
  b.i32(1).f64(0).f64(0).f64(0).f64(2).f64(0).f64(0).u64(1).i32(7).u64(2).i32(1).i32(-1);
  b.i32(1).f64(0).f64(0).f64(0).f64(1).f64(1).f64(0).u64(1).i32(3).u64(0);
  b.i32(2).f64(1).f64(0).f64(0).f64(2).f64(1).f64(0).u64(1).i32(4).u64(0);
  b.text("\n$EndEntities\n$Nodes\n").u64(1).u64(6).u64(10).u64(60);
  b.i32(2).i32(1).i32(0).u64(6);
  for (uint64_t tag : {10, 20, 30, 40, 50, 60}) b.u64(tag);
  for (int i = 0; i < 6; ++i) b.f64(kX[i]).f64(kY[i]).f64(0);
  b.text("\n$EndNodes\n$Elements\n").u64(4).u64(6).u64(1).u64(6);
  b.i32(0).i32(1).i32(15).u64(1).u64(1).u64(10);
  b.i32(1).i32(1).i32(1).u64(2).u64(2).u64(10).u64(30).u64(3).u64(30).u64(20);
  b.i32(2).i32(1).i32(3).u64(1).u64(4).u64(10).u64(30).u64(50).u64(60);
  b.i32(2).i32(2).i32(2).u64(2).u64(5).u64(30).u64(20).u64(40).u64(6).u64(30).u64(40).u64(50);
  b.text("\n$EndElements\n");
  return b.str();
}

std::string msh22_binary_sample() {
  Bytes b;
  b.text("$MeshFormat\n2.2 1 8\n").i32(1).text("\n$EndMeshFormat\n$Nodes\n6\n");
  const int tags[] = {10, 20, 30, 40, 50, 60};
  for (int i = 0; i < 6; ++i) b.i32(tags[i]).f64(kX[i]).f64(kY[i]).f64(0);
  b.text("\n$EndNodes\n$Elements\n6\n");
  b.i32(15).i32(1).i32(2).i32(1).i32(0).i32(1).i32(10);
  b.i32(1).i32(2).i32(2).i32(2).i32(7).i32(1).i32(10).i32(30).i32(3).i32(7).i32(1).i32(30).i32(20);
  b.i32(3).i32(1).i32(2).i32(4).i32(3).i32(1).i32(10).i32(30).i32(50).i32(60);
  b.i32(2).i32(2).i32(2).i32(5).i32(4).i32(2).i32(30).i32(20).i32(40).i32(6).i32(4).i32(2).i32(30).i32(40).i32(50);
  b.text("\n$EndElements\n");
  return b.str();
}

// Binary data is big-endian and starts right after the newline of its keyword line.
std::string vtk_binary_sample(bool version5) {
  Bytes b;
  b.text(version5 ? "# vtk DataFile Version 5.1\n" : "# vtk DataFile Version 4.2\n");
  b.text("sample\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 6 float\n");
  for (int i = 0; i < 6; ++i) b.be_f32(static_cast<float>(kX[i])).be_f32(static_cast<float>(kY[i])).be_f32(0);
  if (version5) {
    b.text("\nCELLS 6 13\nOFFSETS vtktypeint64\n");
    for (int o : kOffsets) b.be_i64(o);
    b.text("\nCONNECTIVITY vtktypeint64\n");
    for (int v : kConnectivity) b.be_i64(v);
  } else {
    b.text("\nCELLS 5 18\n");
    for (int c = 0; c < 5; ++c) {
      b.be_i32(kOffsets[c + 1] - kOffsets[c]);
      for (int k = kOffsets[c]; k < kOffsets[c + 1]; ++k) b.be_i32(kConnectivity[k]);
    }
  }
  b.text("\nCELL_TYPES 5\n");
  for (int t : kTypes) b.be_i32(t);
  b.text("\nPOINT_DATA 6\nSCALARS temperature double 1\nLOOKUP_TABLE default\n");
  for (int i = 0; i < 6; ++i) b.be_f64(10.0 * i);
  b.text("\nCELL_DATA 5\nSCALARS gmsh:physical int 1\nLOOKUP_TABLE default\n");
  for (int r : kRegions) b.be_i32(r);
  b.text("\n");
  return b.str();
}

}  // namespace quadify::io::testing
