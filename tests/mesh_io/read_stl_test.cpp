// STL files written by hand (ASCII) or byte by byte (binary) from the format's description: detection, welding of
// coincident corners, and the errors.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "test_files.hpp"

namespace quadify::io::testing {
namespace {

using Facet = std::array<std::array<float, 3>, 3>;

// A binary STL of `facets`, its 80-byte header starting with `header` (padded with spaces).
std::string binary_stl(const std::vector<Facet>& facets, std::string header = "quadify test") {
  header.resize(80, ' ');
  Bytes b;
  b.text(header).u32(static_cast<uint32_t>(facets.size()));
  for (const Facet& f : facets) {
    for (int k = 0; k < 3; ++k) b.f32(k == 2 ? 1.0f : 0.0f);  // the normal, which the reader ignores
    for (const auto& corner : f) {
      for (float v : corner) b.f32(v);
    }
    b.u16(0);
  }
  return b.str();
}

std::string ascii_stl(const std::vector<Facet>& facets) {
  std::string s = "solid test\n";
  for (const Facet& f : facets) {
    s += "  facet normal 0 0 1\n    outer loop\n";
    for (const auto& c : f) {
      s += "      vertex " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + "\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid test\n";
}

// The unit square as two facets: 6 corners, 4 distinct points.
const std::vector<Facet> kSquare = {Facet{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}, Facet{{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}}};

void expect_square(const ReadResult& r) {
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.mesh.vertices.size(), 4u);  // welded: 6 corners, 4 points
  ASSERT_EQ(r.mesh.triangles.size(), 2u);
  // Shared corners are one vertex: the diagonal (0,0)-(1,1) is in both triangles by index.
  EXPECT_EQ(r.mesh.triangles[0][0], r.mesh.triangles[1][0]);
  EXPECT_EQ(r.mesh.triangles[0][2], r.mesh.triangles[1][1]);
  for (const auto& t : r.mesh.triangles) {
    const auto& V = r.mesh.vertices;
    EXPECT_NEAR(signed_area(xy(V[t[0]]), xy(V[t[1]]), xy(V[t[2]])), 0.5, 1e-15);
  }
  EXPECT_TRUE(has_note(r, "welded 6 facet corners into 4 vertices (2 welded")) << ::testing::PrintToString(r.notes);
}

TEST(ReadStl, AsciiSquare) { expect_square(read_text("square.stl", ascii_stl(kSquare))); }

TEST(ReadStl, BinarySquare) { expect_square(read_text("square.stl", binary_stl(kSquare))); }

TEST(ReadStl, BinaryWhoseHeaderBeginsWithSolidIsReadAsBinary) {
  expect_square(read_text("solid.stl", binary_stl(kSquare, "solid exported by a CAD system")));
}

TEST(ReadStl, KeywordsInAnyCaseAndSeveralSolids) {
  std::string text = ascii_stl({kSquare[0]}) + ascii_stl({kSquare[1]});
  for (const char* word : {"facet normal", "outer loop", "endloop"}) {
    const size_t at = text.find(word);
    for (size_t i = at; i < at + std::string(word).size(); ++i) text[i] = static_cast<char>(std::toupper(text[i]));
  }
  expect_square(read_text("two_solids.stl", text));
}

TEST(ReadStl, CornersWithinTheToleranceWeldOthersDoNot) {
  // The box is 1 x 1 x 0: diagonal sqrt(2), tolerance 1e-9 x sqrt(2) ~ 1.41e-9. Written as ASCII doubles.
  auto square_with_offset = [](double offset) {
    return "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"
           "facet normal 0 0 1\nouter loop\nvertex " +
           std::to_string(offset) + " 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
  };
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", 1e-9);  // 0.71 tolerances: welds
  auto near = square_with_offset(0);
  near.replace(near.rfind("vertex 0.000000 0 0"), 19, std::string("vertex ") + text + " 0 0");
  const ReadResult welded = read_text("near.stl", near);
  ASSERT_TRUE(welded.ok) << welded.error;
  EXPECT_EQ(welded.mesh.vertices.size(), 4u);
  EXPECT_TRUE(has_note(welded, "1 of them within it but not identical")) << ::testing::PrintToString(welded.notes);

  std::snprintf(text, sizeof text, "%.17g", 2e-9);  // 1.41 tolerances: stays apart
  auto far = square_with_offset(0);
  far.replace(far.rfind("vertex 0.000000 0 0"), 19, std::string("vertex ") + text + " 0 0");
  const ReadResult apart = read_text("far.stl", far);
  ASSERT_TRUE(apart.ok) << apart.error;
  EXPECT_EQ(apart.mesh.vertices.size(), 5u);
  EXPECT_TRUE(has_note(apart, "0 of them within it but not identical"));
}

TEST(ReadStl, WeldingAcrossAGridCellBoundaryFindsTheNeighbour) {
  // A 9375000 x 12500000 box (a 3-4-5 triangle): diagonal 15625000, tolerance 0.015625, and the welder's cells are
  // 64 tolerances = 1 wide, counted from the box corner (0, 0). Corners 0.005 either side of x = 5 and of y = 3
  // lie in different cells, 0.01 apart: within the tolerance, they weld only if the neighbouring cell is searched.
  const std::string text = R"(solid grid
facet normal 0 0 1 outer loop vertex 0 0 0 vertex 9375000 0 0 vertex 0 12500000 0 endloop endfacet
facet normal 0 0 1 outer loop vertex 4.995 1 0 vertex 6 1 0 vertex 6 2 0 endloop endfacet
facet normal 0 0 1 outer loop vertex 5.005 1 0 vertex 6 2 0 vertex 5 2 0 endloop endfacet
facet normal 0 0 1 outer loop vertex 7 2.995 0 vertex 8 3 0 vertex 8 4 0 endloop endfacet
facet normal 0 0 1 outer loop vertex 7 3.005 0 vertex 8 4 0 vertex 7 4 0 endloop endfacet
endsolid grid
)";
  const ReadResult r = read_text("cells.stl", text);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mesh.vertices.size(), 11u);  // 15 corners: 3 + 3 + 1 (one welded, one identical) + 3 + 1
  EXPECT_EQ(r.mesh.triangles[2][0], r.mesh.triangles[1][0]);
  EXPECT_EQ(r.mesh.triangles[4][0], r.mesh.triangles[3][0]);
  EXPECT_TRUE(has_note(r, "2 of them within it but not identical")) << ::testing::PrintToString(r.notes);
}

TEST(ReadStl, DegenerateFacetsAreKeptForValidationToName) {
  std::vector<Facet> facets = kSquare;
  facets.push_back(Facet{{{1, 0, 0}, {1, 0, 0}, {1, 1, 0}}});  // two corners the same
  const ReadResult r = read_text("degenerate.stl", binary_stl(facets));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.mesh.triangles.size(), 3u);
  EXPECT_EQ(r.mesh.triangles[2][0], r.mesh.triangles[2][1]);
}

TEST(ReadStl, BinaryOfTheWrongSizeNamesTheCountAndTheBytes) {
  std::string bytes = binary_stl(kSquare);
  bytes.resize(bytes.size() - 7);
  const ReadResult r = read_text("short.stl", bytes);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("short.stl: byte 80: the header says 2 facets, which take 100 bytes, but 93 bytes follow"),
            std::string::npos)
      << r.error;
}

TEST(ReadStl, NonFiniteBinaryCoordinateNamesTheFacetAndByte) {
  std::vector<Facet> facets = kSquare;
  facets[1][2][1] = std::numeric_limits<float>::infinity();
  const ReadResult r = read_text("inf.stl", binary_stl(facets));
  ASSERT_FALSE(r.ok);
  // facet 1 starts at 84 + 50; its corner 2's y after the normal (12) and two corners (24) and x (4)
  EXPECT_NE(r.error.find("inf.stl: byte " + std::to_string(84 + 50 + 12 + 24 + 4) +
                         ": facet 1: corner 2 has a non-finite coordinate"),
            std::string::npos)
      << r.error;
}

TEST(ReadStl, AsciiErrorsNameTheLineAndTheFacet) {
  std::string text = ascii_stl(kSquare);
  text.replace(text.rfind("vertex"), 6, "vortex");
  ReadResult r = read_text("typo.stl", text);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("typo.stl:13: facet 1: expected \"vertex\" (corner 2 of 3), found \"vortex\""),
            std::string::npos)
      << r.error;

  text = ascii_stl(kSquare);
  text.replace(text.find("endloop"), 7, "vertex 5 5 0\nendloop");
  r = read_text("quad.stl", text);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("facet 0: expected \"endloop\" after 3 vertices, found \"vertex\" (only triangular"),
            std::string::npos)
      << r.error;

  text = ascii_stl(kSquare);
  text.replace(text.find("1.000000"), 8, "1.0.0");
  r = read_text("number.stl", text);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("number.stl:5: expected a corner coordinate (a finite number), found \"1.0.0\""),
            std::string::npos)
      << r.error;

  r = read_text("empty.stl", "solid nothing\nendsolid nothing\n");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("empty.stl: no facets found"), std::string::npos) << r.error;
}

TEST(ReadStl, ReadsTheSameTwice) {
  std::vector<Facet> facets;
  for (int i = 0; i < 50; ++i) {
    const float x = static_cast<float>(i % 7) * 0.37f, y = static_cast<float>(i / 7) * 0.29f;
    facets.push_back(Facet{{{x, y, 0}, {x + 0.37f, y, 0}, {x, y + 0.29f, 0}}});
  }
  const ReadResult a = read_text("a.stl", binary_stl(facets)), b = read_text("b.stl", binary_stl(facets));
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
}

}  // namespace
}  // namespace quadify::io::testing
