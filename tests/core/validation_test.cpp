#include "quadify/validation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "fixtures.hpp"

namespace quadify {
namespace {

// The single fault of a mesh that has exactly one.
Fault only_fault(TriMesh mesh) {
  const MeshCheck check = validate_and_orient(mesh);
  EXPECT_EQ(check.status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(check.status.faults().size(), 1u) << check.status.message();
  return check.status.faults().empty() ? Fault{FaultKind::kBadOption, -2, ""} : check.status.faults()[0];
}

TriMesh two_squares() { return testing::structured_grid(2, 1); }  // 6 vertices, 4 triangles

TEST(Validation, ValidGridPasses) {
  TriMesh mesh = testing::structured_grid(4, 3);
  const MeshCheck check = validate_and_orient(mesh);
  EXPECT_TRUE(check.status.is_ok());
  EXPECT_EQ(check.reoriented, 0u);
  EXPECT_EQ(check.adjacency.neighbor.size(), mesh.triangles.size());
}

TEST(Validation, EmptyMesh) {
  const Fault f = only_fault(TriMesh{});
  EXPECT_EQ(f.kind, FaultKind::kEmptyMesh);
  EXPECT_EQ(f.index, -1);
}

TEST(Validation, NonFiniteCoordinateNamesTheVertex) {
  TriMesh mesh = two_squares();
  mesh.vertices[4].y() = NAN;
  const Fault f = only_fault(mesh);
  EXPECT_EQ(f.kind, FaultKind::kNonFiniteCoordinate);
  EXPECT_EQ(f.index, 4);
}

// Finite coordinates whose differences overflow (or whose triangles are too small to score) are named as such, per
// triangle, not as zero area: the user has to rescale, not repair the mesh.
TEST(Validation, EdgesOutsideTheComputableRangeNameTheTriangle) {
  TriMesh huge = two_squares();
  huge.vertices[5] = Point3(1e308, 1e308, 0);  // in triangles 2 and 3 of the 2 × 1 grid
  MeshCheck check = validate_and_orient(huge);
  ASSERT_EQ(check.status.code(), StatusCode::kInvalidArgument);
  std::set<int64_t> named;
  for (const Fault& f : check.status.faults()) {
    EXPECT_EQ(f.kind, FaultKind::kCoordinateRange) << f.message;
    EXPECT_NE(f.message.find("longer than 1e100"), std::string::npos) << f.message;
    named.insert(f.index);
  }
  std::set<int64_t> using_vertex_5;
  for (size_t t = 0; t < huge.triangles.size(); ++t)
    if (std::ranges::find(huge.triangles[t], Index{5}) != huge.triangles[t].end())
      using_vertex_5.insert(static_cast<int64_t>(t));
  EXPECT_EQ(named, using_vertex_5);

  TriMesh tiny = testing::structured_grid(2, 1, 1e-120);
  check = validate_and_orient(tiny);
  ASSERT_EQ(check.status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(check.status.faults().size(), tiny.triangles.size());
  EXPECT_EQ(check.status.faults()[0].kind, FaultKind::kCoordinateRange);
  EXPECT_NE(check.status.faults()[0].message.find("shorter than 1e-100"), std::string::npos);

  TriMesh at_the_limits = testing::structured_grid(2, 1, 1e99);
  EXPECT_TRUE(validate_and_orient(at_the_limits).status.is_ok());
  at_the_limits = testing::structured_grid(2, 1, 1e-99);
  EXPECT_TRUE(validate_and_orient(at_the_limits).status.is_ok());
}

// Subnormal coordinates (1e-310): the squared edges underflow to exactly 0, which once read as "collinear". The
// corners are distinct, so the fault is the range, per triangle; a triangle whose corners all coincide stays zero area.
TEST(Validation, SubnormalCoordinatesAreOutOfRangeNotZeroArea) {
  TriMesh subnormal = testing::structured_grid(2, 1, 1e-310);
  ASSERT_NE(subnormal.vertices[1], subnormal.vertices[0]);  // the grid is still made of distinct points
  MeshCheck check = validate_and_orient(subnormal);
  ASSERT_EQ(check.status.code(), StatusCode::kInvalidArgument);
  ASSERT_EQ(check.status.faults().size(), subnormal.triangles.size());
  for (size_t t = 0; t < subnormal.triangles.size(); ++t) {
    EXPECT_EQ(check.status.faults()[t].kind, FaultKind::kCoordinateRange) << check.status.faults()[t].message;
    EXPECT_EQ(check.status.faults()[t].index, static_cast<int64_t>(t));
  }

  TriMesh one_point = two_squares();
  one_point.vertices[1] = one_point.vertices[0];
  one_point.vertices[4] = one_point.vertices[0];
  size_t zero_area = 0;
  const MeshCheck coincident = validate_and_orient(one_point);
  for (const Fault& f : coincident.status.faults()) {
    if (f.kind == FaultKind::kCoordinateRange) ADD_FAILURE() << f.message;
    zero_area += f.kind == FaultKind::kZeroArea ? 1 : 0;
  }
  EXPECT_GT(zero_area, 0u);
}

TEST(Validation, IndexOutOfRangeNamesTheTriangle) {
  TriMesh mesh = two_squares();
  mesh.triangles[2][1] = 6;
  const Fault f = only_fault(mesh);
  EXPECT_EQ(f.kind, FaultKind::kIndexOutOfRange);
  EXPECT_EQ(f.index, 2);
  EXPECT_NE(f.message.find("6"), std::string::npos);
}

TEST(Validation, RepeatedVertex) {
  TriMesh mesh = two_squares();
  mesh.triangles[3] = {1, 5, 1};
  const Fault f = only_fault(mesh);
  EXPECT_EQ(f.kind, FaultKind::kRepeatedVertex);
  EXPECT_EQ(f.index, 3);
}

TEST(Validation, ZeroAreaIsRelativeToTheTriangleSize) {
  TriMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(2, 1e-13, 0), Point3(0, 1, 0)};
  mesh.triangles = {{0, 1, 3}, {0, 2, 1}};  // triangle 1 is collinear to 1e-13 relative
  Fault f = only_fault(mesh);
  EXPECT_EQ(f.kind, FaultKind::kZeroArea);
  EXPECT_EQ(f.index, 1);
  // The same shape scaled down by 1e-9 is still degenerate; a small but well-shaped triangle is not.
  for (auto& p : mesh.vertices) p *= 1e-9;
  EXPECT_EQ(only_fault(mesh).kind, FaultKind::kZeroArea);
  TriMesh tiny;
  tiny.vertices = {Point3(0, 0, 0), Point3(1e-9, 0, 0), Point3(0, 1e-9, 0)};
  tiny.triangles = {{0, 1, 2}};
  EXPECT_TRUE(validate_and_orient(tiny).status.is_ok());
}

TEST(Validation, DuplicateTriangleNamesTheLaterOne) {
  TriMesh mesh = two_squares();
  mesh.triangles.push_back({4, 1, 0});  // triangle 0 again, rotated
  const Fault f = only_fault(mesh);
  EXPECT_EQ(f.kind, FaultKind::kDuplicateTriangle);
  EXPECT_EQ(f.index, 4);
}

TEST(Validation, NonManifoldEdge) {
  TriMesh mesh = two_squares();
  mesh.vertices.push_back(Point3(1.5, -1, 0));
  mesh.vertices.push_back(Point3(0.5, -1, 0));
  // Edge 0–1 gets a second triangle below it (fine), then a third one (not).
  mesh.triangles.push_back({0, 7, 1});
  mesh.triangles.push_back({0, 6, 1});
  const MeshCheck check = validate_and_orient(mesh);
  ASSERT_EQ(check.status.code(), StatusCode::kInvalidArgument);
  bool found = false;
  for (const Fault& f : check.status.faults()) {
    if (f.kind != FaultKind::kNonManifoldEdge) continue;
    found = true;
    EXPECT_EQ(f.index, 0);
    EXPECT_NE(f.message.find("(0, 1)"), std::string::npos);
  }
  EXPECT_TRUE(found);
}

TEST(Validation, FoldedTriangleIsReportedAsOverlapping) {
  TriMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(2, 0, 0), Point3(1, 1, 0), Point3(1, 0.5, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}};  // both on the same side of edge 0–1
  const Fault f = only_fault(mesh);
  EXPECT_EQ(f.kind, FaultKind::kOverlappingTriangles);
  EXPECT_EQ(f.index, 1);
}

TEST(Validation, ClockwiseTrianglesAreReorientedAndCounted) {
  TriMesh mesh = testing::structured_grid(3, 3);
  std::swap(mesh.triangles[1][1], mesh.triangles[1][2]);
  std::swap(mesh.triangles[7][0], mesh.triangles[7][1]);
  const MeshCheck check = validate_and_orient(mesh);
  ASSERT_TRUE(check.status.is_ok()) << check.status.message();
  EXPECT_EQ(check.reoriented, 2u);
  EXPECT_NEAR(testing::area(mesh), 9.0, 1e-14);  // every triangle counter-clockwise again
}

TEST(Validation, BadRegionsAndTaggedEdges) {
  TriMesh mesh = two_squares();
  mesh.regions = {1, 2};
  mesh.tagged_edges = {{0, 1, 1}, {0, 5, 1}, {2, 2, 1}, {0, 9, 1}};
  const MeshCheck check = validate_and_orient(mesh);
  ASSERT_EQ(check.status.faults().size(), 4u) << check.status.message();
  EXPECT_EQ(check.status.faults()[0].kind, FaultKind::kBadRegion);
  EXPECT_EQ(check.status.faults()[1].kind, FaultKind::kBadConstrainedEdge);
  EXPECT_EQ(check.status.faults()[1].index, 1);  // 0–5 is no edge of the mesh
  EXPECT_EQ(check.status.faults()[2].index, 2);
  EXPECT_EQ(check.status.faults()[3].index, 3);
}

TEST(Validation, EveryFaultIsListedInTriangleOrder) {
  TriMesh mesh = testing::structured_grid(20, 20);
  for (auto& t : mesh.triangles) t[0] = t[1];  // 800 repeated-vertex faults
  const MeshCheck check = validate_and_orient(mesh);
  EXPECT_EQ(check.status.fault_count(), 800u);
  ASSERT_EQ(check.status.faults().size(), 800u);
  for (size_t t = 0; t < 800; ++t) {
    EXPECT_EQ(check.status.faults()[t].kind, FaultKind::kRepeatedVertex);
    EXPECT_EQ(check.status.faults()[t].index, static_cast<int64_t>(t));
  }
}

}  // namespace
}  // namespace quadify
