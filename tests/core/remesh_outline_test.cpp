// What remesh makes of an input whose kept edges (boundary, region borders, tagged edges) cannot all be kept as they
// are: a T-junction (the mesh does not conform) or two boundary edges that cross (the mesh overlaps itself). Both are
// the user's input, so both are named faults in the input's own vertex numbers, never an internal error. The
// T-junction converts without remesh, and with flip, which keeps every edge it does not flip; an overlap converts
// with no method.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "quadify/pipeline.hpp"

namespace quadify {
namespace {

// Two unit squares side by side, the right one split at the middle of the shared side, (1, 0.5), vertex 4, which the
// left square's side 1–2 passes through: a T-junction. Vertices 5 and 6 are the right square's far corners.
TriMesh t_junction() {
  TriMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0.5, 0}, {2, 0, 0}, {2, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 5, 4}, {4, 5, 6}, {4, 6, 2}};
  return mesh;
}

// Two squares that share no vertex and overlap: each is a valid mesh, together they cover some area twice. The
// second square's lower side, 4–5 at y = 0.5, crosses the first square's right side, 1–2 at x = 1.
TriMesh overlapping_squares() {
  TriMesh mesh;
  mesh.vertices = {{0, 0, 0},     {1, 0, 0},     {1, 1, 0},     {0, 1, 0},
                   {0.5, 0.5, 0}, {1.5, 0.5, 0}, {1.5, 1.5, 0}, {0.5, 1.5, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  return mesh;
}

// A unit square lying inside a 3 × 3 one, the two sharing no vertex and no edge: no boundary edge crosses another,
// but the unit square's area is covered twice.
TriMesh square_in_a_square() {
  TriMesh mesh;
  mesh.vertices = {{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {0, 3, 0}, {1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {1, 2, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  return mesh;
}

ConvertResult convert_with(const TriMesh& mesh, Retriangulation method) {
  ConvertOptions options;
  options.retriangulate = method;
  return convert(mesh, options);
}

TEST(RemeshOutline, ATJunctionIsTheInputsFaultNamedByItsVertices) {
  const ConvertResult result = convert_with(t_junction(), Retriangulation::kRemesh);
  ASSERT_EQ(result.status.code(), StatusCode::kInvalidArgument) << result.status.message();
  ASSERT_EQ(result.status.faults().size(), 1u);
  const Fault& fault = result.status.faults()[0];
  EXPECT_EQ(fault.kind, FaultKind::kOverlappingTriangles);
  // Triangle 0 is the only one on the edge 1–2 that passes through vertex 4.
  EXPECT_EQ(fault.index, 0);
  EXPECT_NE(fault.message.find("(1, 2) passes through point 4 (1, 0.5)"), std::string::npos) << fault.message;
  EXPECT_LE(fault.message.size(), 200u) << "the gRPC trailers keep 200 characters of a fault's message";
  EXPECT_TRUE(result.retriangulated.triangles.empty());
}

// Validation names them (planar_overlap_test.cpp) before any retriangulation, remesh or not.
TEST(RemeshOutline, AnOverlappingInputIsNamedWhateverTheMethod) {
  for (const Retriangulation method : {Retriangulation::kNone, Retriangulation::kFlip, Retriangulation::kRemesh}) {
    for (const TriMesh& mesh : {overlapping_squares(), square_in_a_square()}) {
      const ConvertResult result = convert_with(mesh, method);
      ASSERT_EQ(result.status.code(), StatusCode::kInvalidArgument) << result.status.message();
      ASSERT_EQ(result.status.faults().size(), 1u);
      EXPECT_EQ(result.status.faults()[0].kind, FaultKind::kOverlappingTriangles);
      EXPECT_TRUE(result.retriangulated.triangles.empty());
    }
  }
}

// A boundary vertex a denormal away from the line of its neighbours: exact predicates cannot place it beside the
// mesh's unit coordinates, so remesh names it (the pairing, which needs no exact predicate, converts it).
TEST(RemeshOutline, ABoundaryCoordinateTooNearZeroIsNamed) {
  TriMesh mesh = t_junction();
  mesh.vertices[4] = {1, 0.5, 0};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 5, 6}, {1, 6, 2}};
  mesh.vertices[5].y() = 1e-320;  // (2, 1e-320): vertex 4 is now unused, which validation allows
  mesh.vertices.pop_back();
  mesh.vertices.push_back({2, 1, 0});
  const ConvertResult result = convert_with(mesh, Retriangulation::kRemesh);
  ASSERT_EQ(result.status.code(), StatusCode::kInvalidArgument) << result.status.message();
  ASSERT_EQ(result.status.faults().size(), 1u);
  const Fault& fault = result.status.faults()[0];
  EXPECT_EQ(fault.kind, FaultKind::kCoordinateRange);
  EXPECT_EQ(fault.index, 2) << "the first triangle of vertex 5";
  char y[32];
  std::snprintf(y, sizeof y, "%.9g", 1e-320);
  EXPECT_NE(fault.message.find("point 5 (2, " + std::string(y) + ")"), std::string::npos) << fault.message;
  EXPECT_TRUE(convert_with(mesh, Retriangulation::kNone).status.is_ok());
}

TEST(RemeshOutline, TheTJunctionConvertsWithoutRemesh) {
  for (const Retriangulation method : {Retriangulation::kNone, Retriangulation::kFlip}) {
    const ConvertResult result = convert_with(t_junction(), method);
    EXPECT_TRUE(result.status.is_ok()) << result.status.message();
    EXPECT_EQ(2 * result.mesh.quads.size() + result.mesh.triangles.size(), t_junction().triangles.size());
  }
}

}  // namespace
}  // namespace quadify
