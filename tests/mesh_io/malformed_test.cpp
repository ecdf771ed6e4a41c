// Malformed files: each error names the file, the line (text) or byte offset (binary), and what was expected.
// Truncating or corrupting valid files anywhere must give an error or a mesh, never a crash or a hang.
#include <gtest/gtest.h>

#include <cstdint>

#include "samples.hpp"
#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

struct Case {
  const char* name;  // test name and file name stem
  const char* file;  // file name (extension picks the reader)
  std::string contents;
  std::string expected;  // the error must end with this (after the directory part of the path)
};

// A .msh 4.1 file whose $Elements block (line 18 on) is given: nodes 1 (0,0) 2 (1,0) 3 (1,1) 4 (0,1) at
// lines 11-14.
std::string msh41(const std::string& nodes_header, const std::string& coordinates, const std::string& elements) {
  return "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n" + nodes_header + "\n2 1 0 4\n1\n2\n3\n4\n" + coordinates +
         "$EndNodes\n$Elements\n1 1 1 1\n" + elements + "$EndElements\n";
}
const std::string kNodes = "1 4 1 4", kCoordinates = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

std::string vtk(const std::string& points, const std::string& cells, const std::string& types) {
  return "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n" + points + "\nCELLS " +
         cells + "\nCELL_TYPES 1\n" + types + "\n";
}
const std::string kPoints = "0 0 0 1 0 0 0 1 0";

std::vector<Case> cases() {
  return {
      {"MshTooFewNodeTags", "bad.msh", msh41(kNodes, kCoordinates, "2 1 3 1\n1 1 2 3\n"),
       "bad.msh:19: expected 4 node tags, found 3"},
      {"MshTooManyNodeTags", "bad.msh", msh41(kNodes, kCoordinates, "2 1 2 1\n1 1 2 3 4\n"),
       "bad.msh:19: expected 3 node tags, found more"},
      {"MshUnknownNodeTag", "bad.msh", msh41(kNodes, kCoordinates, "2 1 2 1\n1 1 2 99\n"),
       "bad.msh:19: element 1 refers to node tag 99, which is not in $Nodes"},
      {"MshNonNumericCoordinate", "bad.msh", msh41(kNodes, "0 0 0\n1 zero 0\n1 1 0\n0 1 0\n", "2 1 2 1\n1 1 2 3\n"),
       "bad.msh:12: expected the y coordinate (a finite number), found \"zero\""},
      {"MshNanCoordinate", "bad.msh", msh41(kNodes, "0 0 0\n1 nan 0\n1 1 0\n0 1 0\n", "2 1 2 1\n1 1 2 3\n"),
       "bad.msh:12: expected the y coordinate (a finite number), found \"nan\""},
      {"MshHugeNodeCount", "bad.msh", msh41("1 99999999999 1 99999999999", kCoordinates, "2 1 2 1\n1 1 2 3\n"),
       "bad.msh:5: header says 99999999999 nodes, more than the"},
      {"MshHugeBlock", "bad.msh",
       "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n2 1 0 4000000000000\n" + std::string(64, '\n'),
       "bad.msh:6: node blocks hold more nodes than the header's 4"},
      {"MshNegativeCount", "bad.msh", msh41("1 -4 1 4", kCoordinates, ""),
       "bad.msh:5: expected the number of nodes (non-negative), found -4"},
      {"MshFewerNodesThanHeader", "bad.msh", msh41("1 5 1 5", kCoordinates, "2 1 2 1\n1 1 2 3\n"),
       "bad.msh:14: expected 5 nodes, found 4"},
      {"MshDuplicateNodeTag", "bad.msh",
       "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n2\n0 0 0\n1 0 0\n1 1 0\n$EndNodes\n",
       "bad.msh:12: node tag 2 appears twice"},
      {"MshTruncatedText", "bad.msh",
       "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 1 2\n2 1 0 2\n1\n2\n0.0000000000 0.0000000000 "
       "0\n1.0000000000\n",
       "bad.msh:10: expected the y coordinate, found end of line"},
      {"MshMissingEnd", "bad.msh",
       "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n2 1 0 1\n1\n0 0 0\n$Elements\n",
       "bad.msh:9: expected $EndNodes, found \"$Elements\""},
      {"MshUnsupportedVersion", "bad.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n",
       "bad.msh:2: expected format version 4.1 or 2.2, found \"4\" (unsupported)"},
      {"MshNotAMshFile", "bad.msh", "solid cube\n",
       "bad.msh:1: expected a section header like $Nodes, found \"solid\""},
      {"MshEmpty", "bad.msh", "", "bad.msh:1: expected a section header like $Nodes, found end of line"},
      {"MshElementsFirst", "bad.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Elements\n0\n$EndElements\n",
       "bad.msh:4: $Elements before $Nodes"},
      {"Msh22HugeElementCount", "bad.msh",
       "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n123456789012\n",
       "bad.msh:9: header says 123456789012 elements, more than the"},
      {"Msh22NonNumericTag", "bad.msh",
       "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1\n1 2 2 0 x "
       "1 2 3\n",
       "bad.msh:12: expected an element tag value (an integer), found \"x\""},
      {"MshOnlyLines", "bad.msh", msh41(kNodes, kCoordinates, "1 1 1 1\n1 1 2\n"),
       "bad.msh: no triangles or quads found"},

      {"VtkPointIndexOutOfRange", "bad.vtk", vtk(kPoints, "1 4\n3 0 1 7", "5"),
       "bad.vtk:8: expected a point index in [0, 2], found 7"},
      {"VtkCellSizeMismatch", "bad.vtk", vtk(kPoints, "1 4\n3 0 1 2", "9"),
       "bad.vtk:10: cell 0 has 3 points, but VTK type 9 needs 4"},
      {"VtkNonNumeric", "bad.vtk", vtk("0 0 0 1 x 0 0 1 0", "1 4\n3 0 1 2", "5"),
       "bad.vtk:6: expected a point coordinate (a finite number), found \"x\""},
      {"VtkHugePointCount", "bad.vtk",
       "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 100000000000 double\n0 0 0\n",
       "bad.vtk:5: header says 300000000000 point coordinates, more than the"},
      {"VtkHugeCellList", "bad.vtk", vtk(kPoints, "1 4000000000\n3 0 1 2", "5"),
       "bad.vtk:7: header says 4000000000 cell list entries, more than the"},
      {"VtkCellListTooShort", "bad.vtk", vtk(kPoints, "2 5\n3 0 1 2\n3 0 1 2", "5"),
       "bad.vtk:9: expected the number of points of a cell in [0, 0], found 3"},
      {"VtkTypesCountMismatch", "bad.vtk",
       "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 "
       "4\n3 0 1 "
       "2\nCELL_TYPES 2\n5 5\n",
       "bad.vtk:9: expected 1 cell types (one per cell), found 2"},
      {"VtkCellDataCountMismatch", "bad.vtk", vtk(kPoints, "1 4\n3 0 1 2", "5") + "CELL_DATA 2\n",
       "bad.vtk:11: expected 1 cell data values, found 2"},
      {"VtkUnsupportedDataset", "bad.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n",
       "bad.vtk:4: expected dataset UNSTRUCTURED_GRID or POLYDATA, found \"STRUCTURED_POINTS\" (unsupported)"},
      {"VtkNotVtk", "bad.vtk", "hello\n", "bad.vtk:1: expected \"# vtk DataFile Version x.x\", found \"hello\""},
      {"VtkUnknownKeyword", "bad.vtk", vtk(kPoints, "1 4\n3 0 1 2", "5") + "BLOB 3\n",
       "bad.vtk:11: expected a VTK section keyword (POINTS, CELLS, CELL_TYPES, CELL_DATA, ...), found \"BLOB\""},
      {"VtkTruncatedBinary", "bad.vtk",
       "# vtk DataFile Version 4.2\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 float\nabcdefgh",
       "bad.vtk: byte 76: header says 3 point coordinates, more than the 8 bytes left in the file can hold"},

      {"ObjIndexOutOfRange", "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 5\n",
       "bad.obj:4: vertex index 5 is out of range: 3 vertices are defined so far"},
      {"ObjIndexZero", "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
       "bad.obj:4: vertex index 0 is out of range: 3 vertices are defined so far"},
      {"ObjNegativeTooFar", "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
       "bad.obj:4: vertex index -4 is out of range: 3 vertices are defined so far"},
      {"ObjNonNumeric", "bad.obj", "v 1 x 0\n", "bad.obj:1: expected the y coordinate (a finite number), found \"x\""},
      {"ObjShortFace", "bad.obj", "v 0 0 0\nv 1 0 0\n\nf 1 2\n",
       "bad.obj:4: expected at least 3 vertices in a face, found 2"},
      {"ObjNoFaces", "bad.obj", "v 0 0 0\n", "bad.obj: no triangles or quads found"},

      {"OffBadHeader", "bad.off", "PLY\n3 1 0\n",
       "bad.off:1: expected the header OFF (or COFF, NOFF, CNOFF, STOFF), found \"PLY\""},
      {"OffHugeCount", "bad.off", "OFF\n4000000000 1 0\n", "bad.off:2: header says 4000000000 vertices, more than the"},
      {"OffIndexOutOfRange", "bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       "bad.off:6: vertex index 3 is out of range [0, 3)"},
      {"OffTooFewVertices", "bad.off", "OFF\n4 1 0\n0.000 0.000 0.000\n1.000 0.000 0.000\n0.000 1.000 0.000\n",
       "bad.off:6: expected 4 vertices, found 3"},
      {"OffTooFewFaces", "bad.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "bad.off:7: expected 2 faces, found 1"},
  };
}

class Malformed : public ::testing::TestWithParam<Case> {};

TEST_P(Malformed, ReportsFileLineAndExpectation) {
  const Case& c = GetParam();
  const ReadResult r = read_text(c.file, c.contents);
  ASSERT_FALSE(r.ok);
  const std::string want = "/" + c.expected;
  EXPECT_NE(r.error.find(want), std::string::npos) << "error: " << r.error << "\nwanted: " << want;
  EXPECT_TRUE(r.mesh.vertices.empty() && r.mesh.triangles.empty());
}

INSTANTIATE_TEST_SUITE_P(Files, Malformed, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// ---- binary .msh: byte offsets ----

TEST(MalformedBinary, TruncatedMshNamesTheByteOffset) {
  const std::string full = msh41_binary_sample();
  const size_t count_at = full.find("$Elements\n") + 10 + 8;  // the second size_t: the number of elements
  const ReadResult r = read_text("cut.msh", full.substr(0, count_at + 3));
  ASSERT_FALSE(r.ok);
  const std::string want = "cut.msh: byte " + std::to_string(count_at) +
                           ": expected the number of elements (8 bytes), but the file ends after 3 more";
  EXPECT_NE(r.error.find(want), std::string::npos) << r.error;
}

TEST(MalformedBinary, TruncationInsideABlockIsCaughtByTheCountCheck) {
  // The nodes header says 6 nodes (32 bytes each at least); cutting inside the 4th node tag leaves 49 bytes.
  const std::string full = msh41_binary_sample();
  const size_t header = full.find("$Nodes\n") + 7;
  const ReadResult r = read_text("cut.msh", full.substr(0, header + 32 + 20 + 3 * 8 + 5));
  ASSERT_FALSE(r.ok);
  const std::string want = "cut.msh: byte " + std::to_string(header + 24) +
                           ": header says 6 nodes, more than the 49 bytes left in the file can hold";
  EXPECT_NE(r.error.find(want), std::string::npos) << r.error;
}

TEST(MalformedBinary, HugeBinaryNodeCount) {
  Bytes b;
  b.text("$MeshFormat\n4.1 1 8\n")
      .i32(1)
      .text("\n$EndMeshFormat\n$Nodes\n")
      .u64(1)
      .u64(uint64_t{1} << 40)
      .u64(1)
      .u64(1);
  const ReadResult r = read_text("huge.msh", b.str());
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("header says 1099511627776 nodes"), std::string::npos) << r.error;
}

TEST(MalformedBinary, UnknownNodeTagInBinaryElement) {
  std::string bytes = msh41_binary_sample();
  // The last element (tag 6: nodes 30 40 50) is the last 3 size_t before "\n$EndElements\n"; make 50 into 99.
  const size_t at = bytes.rfind("\n$EndElements") - 8;
  bytes[at] = 99;
  const ReadResult r = read_text("tag.msh", bytes);
  ASSERT_FALSE(r.ok);
  const std::string want =
      "tag.msh: byte " + std::to_string(at) + ": element 6 refers to node tag 99, which is not in $Nodes";
  EXPECT_NE(r.error.find(want), std::string::npos) << r.error;
}

TEST(MalformedBinary, WrongEndiannessMarker) {
  Bytes b;
  b.text("$MeshFormat\n4.1 1 8\n").i32(7).text("\n$EndMeshFormat\n");
  const ReadResult r = read_text("endian.msh", b.str());
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("endian.msh: byte 20: expected the int 1 after the binary format line, found 7"),
            std::string::npos)
      << r.error;
}

// ---- robustness: every prefix and seeded corruptions of valid files ----

struct Sample {
  const char* file;
  std::string contents;
};

std::vector<Sample> samples() {
  return {{"a.msh", msh41_ascii_sample()},
          {"b.msh", msh41_binary_sample()},
          {"c.msh", msh22_ascii_sample()},
          {"d.msh", msh22_binary_sample()},
          {"e.vtk", vtk_binary_sample(false)},
          {"f.vtk", vtk_binary_sample(true)},
          {"g.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 1 2 3\n"},
          {"h.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf -3 -2 -1\n"}};
}

TEST(Robustness, EveryTruncationFailsCleanlyOrReadsAPrefixMesh) {
  for (const auto& sample : samples()) {
    const ReadResult whole = read_text(sample.file, sample.contents);
    ASSERT_TRUE(whole.ok) << whole.error;
    for (size_t n = 0; n < sample.contents.size(); ++n) {
      const ReadResult r = read_text(sample.file, sample.contents.substr(0, n));
      if (r.ok) {
        // Only whitespace may be missing, or (OBJ) whole trailing records.
        EXPECT_LE(r.mesh.triangles.size() + r.mesh.quads.size(), whole.mesh.triangles.size() + whole.mesh.quads.size());
      } else {
        EXPECT_EQ(r.error.rfind((test_dir() / sample.file).string(), 0), 0u) << r.error;
      }
    }
  }
}

TEST(Robustness, CorruptedBytesNeverCrash) {
  uint64_t state = 12345;  // a fixed-seed LCG: the same corruptions on every run
  auto next = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<uint32_t>(state >> 33);
  };
  for (const auto& sample : samples()) {
    for (int trial = 0; trial < 300; ++trial) {
      std::string bytes = sample.contents;
      const int flips = 1 + static_cast<int>(next() % 4);
      for (int f = 0; f < flips; ++f) bytes[next() % bytes.size()] = static_cast<char>(next() & 0xff);
      const ReadResult r = read_text(sample.file, bytes);
      if (!r.ok) {
        EXPECT_FALSE(r.error.empty());
      } else {
        for (const auto& t : r.mesh.triangles) {
          for (Index v : t) ASSERT_LT(v, r.mesh.vertices.size());
        }
        for (const auto& q : r.mesh.quads) {
          for (Index v : q) ASSERT_LT(v, r.mesh.vertices.size());
        }
      }
    }
  }
}

// ---- Triangle pair ----

TEST(MalformedTriangle, MissingEleFile) {
  write_file("lonely.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  const ReadResult r = read_mesh(test_dir() / "lonely.node");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("lonely.ele: no such file"), std::string::npos) << r.error;
}

TEST(MalformedTriangle, VertexNumberOutOfRange) {
  write_file("t.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  write_file("t.ele", "1 3 0\n1 1 2 9\n");
  const ReadResult r = read_mesh(test_dir() / "t.node");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("t.ele:2: vertex number 9 is out of range [1, 3]"), std::string::npos) << r.error;
}

TEST(MalformedTriangle, VerticesOutOfOrder) {
  write_file("o.node", "3 2 0 0\n# first\n0 0 0\n2 1 0\n1 0 1\n");
  write_file("o.ele", "1 3 0\n0 0 1 2\n");
  const ReadResult r = read_mesh(test_dir() / "o.ele");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("o.node:4: expected vertex number 1, found 2"), std::string::npos) << r.error;
}

TEST(MalformedTriangle, FractionalRegionAttribute) {
  write_file("f.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  write_file("f.ele", "1 3 1\n1 1 2 3 0.5\n");
  const ReadResult r = read_mesh(test_dir() / "f.node");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("f.ele:2: expected an integer region attribute, found 0.5"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace quadify::io::testing
