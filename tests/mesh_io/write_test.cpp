// Writers: what is written reads back the same, for every writable format; bad meshes and paths are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

// Two quads and two triangles on a 3 × 1 strip with awkward coordinates; regions 1 and 5; two edge tags.
QuadMesh mixed_mesh() {
  QuadMesh m;
  const double xs[] = {0, 0.1, 1.0 / 3.0, 2.5e-7};
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 4; ++i) m.vertices.emplace_back(i + xs[i], j * 1.7 + (i == 3 ? 1e-12 : 0), 0);
  }
  m.quads = {{0, 1, 5, 4}, {1, 2, 6, 5}};
  m.triangles = {{2, 3, 7}, {2, 7, 6}};
  m.quad_regions = {1, 5};
  m.triangle_regions = {5, 5};
  m.tagged_edges = {{0, 1, 3}, {1, 2, 3}, {3, 7, 9}};
  return m;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void expect_same_geometry(const QuadMesh& want, const QuadMesh& got) {
  ASSERT_EQ(got.vertices.size(), want.vertices.size());
  for (size_t i = 0; i < want.vertices.size(); ++i) {
    EXPECT_EQ(got.vertices[i].x(), want.vertices[i].x()) << "vertex " << i;  // exact: shortest round-trip form
    EXPECT_EQ(got.vertices[i].y(), want.vertices[i].y()) << "vertex " << i;
    EXPECT_EQ(got.vertices[i].z(), want.vertices[i].z()) << "vertex " << i;
  }
  EXPECT_EQ(got.quads, want.quads);
  EXPECT_EQ(got.triangles, want.triangles);
}

TEST(Write, MshRoundTripKeepsRegionsAndTaggedEdges) {
  const QuadMesh m = mixed_mesh();
  const auto path = test_dir() / "out.msh";
  ASSERT_EQ(write_mesh(path, m), "");
  const ReadResult r = read_mesh(path);
  ASSERT_TRUE(r.ok) << r.error;
  expect_same_geometry(m, r.mesh);
  EXPECT_EQ(r.mesh.quad_regions, m.quad_regions);
  EXPECT_EQ(r.mesh.triangle_regions, m.triangle_regions);
  ASSERT_EQ(r.mesh.tagged_edges.size(), 3u);
  for (size_t e = 0; e < 3; ++e) {
    EXPECT_EQ(r.mesh.tagged_edges[e].v0, m.tagged_edges[e].v0);
    EXPECT_EQ(r.mesh.tagged_edges[e].v1, m.tagged_edges[e].v1);
    EXPECT_EQ(r.mesh.tagged_edges[e].tag, m.tagged_edges[e].tag);
  }
  EXPECT_TRUE(r.notes.empty()) << ::testing::PrintToString(r.notes);
  EXPECT_EQ(slurp(path).rfind("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", 0), 0u);
}

TEST(Write, VtkRoundTripKeepsRegions) {
  const QuadMesh m = mixed_mesh();
  const auto path = test_dir() / "out.vtk";
  ASSERT_EQ(write_mesh(path, m), "");
  const ReadResult r = read_mesh(path);
  ASSERT_TRUE(r.ok) << r.error;
  expect_same_geometry(m, r.mesh);
  EXPECT_EQ(r.mesh.quad_regions, m.quad_regions);
  EXPECT_EQ(r.mesh.triangle_regions, m.triangle_regions);
  EXPECT_TRUE(r.mesh.tagged_edges.empty());  // .vtk carries no tagged edges
  EXPECT_NE(slurp(path).find("CELL_DATA 4\nSCALARS region int 1\nLOOKUP_TABLE default\n"), std::string::npos);
}

TEST(Write, ObjRoundTripKeepsGeometry) {
  const QuadMesh m = mixed_mesh();
  const auto path = test_dir() / "out.obj";
  ASSERT_EQ(write_mesh(path, m), "");
  const ReadResult r = read_mesh(path);
  ASSERT_TRUE(r.ok) << r.error;
  expect_same_geometry(m, r.mesh);
  EXPECT_TRUE(r.mesh.quad_regions.empty());
}

TEST(Write, WithoutRegionsNothingIsInvented) {
  QuadMesh m = mixed_mesh();
  m.quad_regions.clear();
  m.triangle_regions.clear();
  m.tagged_edges.clear();
  for (const char* name : {"plain.msh", "plain.vtk"}) {
    const auto path = test_dir() / name;
    ASSERT_EQ(write_mesh(path, m), "");
    const ReadResult r = read_mesh(path);
    ASSERT_TRUE(r.ok) << r.error;
    expect_same_geometry(m, r.mesh);
    EXPECT_TRUE(r.mesh.quad_regions.empty() && r.mesh.triangle_regions.empty()) << name;
  }
  EXPECT_EQ(slurp(test_dir() / "plain.vtk").find("CELL_DATA"), std::string::npos);
}

TEST(Write, RegionZeroBesidePositiveRegionsRoundTripsThroughMsh) {
  QuadMesh m = mixed_mesh();
  m.quad_regions = {0, 2};
  const auto path = test_dir() / "zero.msh";
  ASSERT_EQ(write_mesh(path, m), "");
  const ReadResult r = read_mesh(path);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.quad_regions, std::vector<int32_t>({0, 2}));
  EXPECT_EQ(r.mesh.triangle_regions, m.triangle_regions);
}

TEST(Write, RefusesWhatTheFormatCannotHold) {
  QuadMesh m = mixed_mesh();
  m.triangle_regions[0] = -4;
  EXPECT_NE(write_mesh(test_dir() / "neg.msh", m).find("region -4 cannot be a Gmsh physical tag"), std::string::npos);
  m = mixed_mesh();
  m.tagged_edges[0].tag = 0;
  EXPECT_NE(write_mesh(test_dir() / "tag.msh", m).find("edge tag 0 cannot be a Gmsh physical tag"), std::string::npos);
}

TEST(Write, RefusesInvalidMeshesAndPaths) {
  QuadMesh m = mixed_mesh();
  m.triangles[1][2] = 8;
  EXPECT_NE(write_mesh(test_dir() / "bad.obj", m).find("invalid mesh: triangle 1 refers to vertex 8 of 8"),
            std::string::npos);
  m = mixed_mesh();
  m.quad_regions.pop_back();
  EXPECT_NE(write_mesh(test_dir() / "bad.vtk", m).find("invalid mesh: 1 quad regions for 2 quads"), std::string::npos);
  EXPECT_NE(write_mesh(test_dir() / "x.off", mixed_mesh()).find("cannot write this format"), std::string::npos);
  EXPECT_NE(write_mesh(test_dir() / "no" / "such" / "dir.msh", mixed_mesh()).find("cannot open for writing"),
            std::string::npos);
}

TEST(Write, FixtureThroughEveryWritableFormat) {
  const ReadResult original = read_mesh(std::filesystem::path(QUADIFY_TEST_DATA_DIR) / "two_regions.msh");
  ASSERT_TRUE(original.ok) << original.error;
  for (const char* name : {"copy.msh", "copy.vtk", "copy.obj"}) {
    ASSERT_EQ(write_mesh(test_dir() / name, original.mesh), "");
    const ReadResult copy = read_mesh(test_dir() / name);
    ASSERT_TRUE(copy.ok) << copy.error;
    expect_same_geometry(original.mesh, copy.mesh);
    if (std::string(name) != "copy.obj") {
      EXPECT_EQ(copy.mesh.triangle_regions, original.mesh.triangle_regions);
    }
  }
}

// The bytes of `v` in this machine's order, or reversed (big-endian on this little-endian machine).
std::string bytes_of(double v, bool reversed) {
  std::string b(sizeof v, '\0');
  std::memcpy(b.data(), &v, sizeof v);
  if (reversed) std::reverse(b.begin(), b.end());
  return b;
}

TEST(Write, BinaryMshAndVtkReadBackExactly) {
  const QuadMesh m = mixed_mesh();
  for (const char* name : {"binary.msh", "binary.vtk"}) {
    SCOPED_TRACE(name);
    const auto path = test_dir() / name;
    ASSERT_EQ(write_mesh(path, m, {.binary = true}), "");
    const ReadResult r = read_mesh(path);
    ASSERT_TRUE(r.ok) << r.error;
    expect_same_geometry(m, r.mesh);
    EXPECT_EQ(r.mesh.quad_regions, m.quad_regions);
    EXPECT_EQ(r.mesh.triangle_regions, m.triangle_regions);
    const std::string bytes = slurp(path);
    const bool vtk = std::string(name) == "binary.vtk";
    EXPECT_EQ(bytes.find(vtk ? "\nBINARY\n" : "$MeshFormat\n4.1 1 8\n"), vtk ? 39u : 0u);  // after the title line
    // Vertex 2's x, 1/3 + 2, is in the file as the double itself (Gmsh: this machine's order; VTK: big-endian),
    // and not as text.
    EXPECT_NE(bytes.find(bytes_of(2 + 1.0 / 3.0, vtk)), std::string::npos);
    EXPECT_EQ(bytes.find("2.3333333333333335"), std::string::npos);
    EXPECT_EQ(r.mesh.tagged_edges.size(), vtk ? 0u : 3u);
  }
}

TEST(Write, BinaryObjIsRefused) {
  const std::string error = write_mesh(test_dir() / "binary.obj", mixed_mesh(), {.binary = true});
  EXPECT_NE(error.find(".obj has no binary form"), std::string::npos) << error;
}

// More than the writer's 1 MiB buffer, in both encodings: what is read back is what was written.
TEST(Write, FilesLargerThanTheBufferReadBackExactly) {
  QuadMesh m;
  constexpr int kSide = 300;  // 180k triangles: about 6 MB of ASCII .msh
  for (int j = 0; j <= kSide; ++j) {
    for (int i = 0; i <= kSide; ++i) m.vertices.emplace_back(i / 7.0, j / 3.0 + i * 1e-9, (i - j) / 11.0);
  }
  auto v = [](int i, int j) { return static_cast<Index>(i + (kSide + 1) * j); };
  for (int j = 0; j < kSide; ++j) {
    for (int i = 0; i < kSide; ++i) {
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  }
  for (const bool binary : {false, true}) {
    for (const char* name : {"large.msh", "large.vtk"}) {
      SCOPED_TRACE(std::string(name) + (binary ? " binary" : " ASCII"));
      ASSERT_EQ(write_mesh(test_dir() / name, m, {.binary = binary}), "");
      EXPECT_GT(std::filesystem::file_size(test_dir() / name), 2u << 20);
      const ReadResult r = read_mesh(test_dir() / name);
      ASSERT_TRUE(r.ok) << r.error;
      EXPECT_EQ(r.dimension, 3);
      expect_same_geometry(m, r.mesh);
    }
  }
}

TEST(Write, AFullDiskIsAWriteError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const auto link = test_dir() / "full.msh";
  std::filesystem::remove(link);
  std::filesystem::create_symlink("/dev/full", link);
  const std::string error = write_mesh(link, mixed_mesh());
  EXPECT_NE(error.find("full.msh: write error"), std::string::npos) << error;
}

}  // namespace
}  // namespace quadify::io::testing
