#include "quadify/split.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/quality.hpp"

namespace quadify {
namespace {

TEST(Split, OneQuadAndOneTriangleByHand) {
  // Unit square 0 1 2 3 plus triangle 1 4 2 on its right: 5 vertices, 6 edges (1–2 shared), 2 faces.
  QuadMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0), Point3(2, 0.5, 0)};
  mesh.quads = {{0, 1, 2, 3}};
  mesh.quad_sources = {{0, 1}};
  mesh.triangles = {{1, 4, 2}};
  mesh.triangle_sources = {2};
  const QuadMesh out = split_to_all_quads(mesh);
  EXPECT_EQ(out.vertices.size(), 5u + 6u + 2u);
  EXPECT_TRUE(out.triangles.empty());
  ASSERT_EQ(out.quads.size(), 4u + 3u);
  EXPECT_NEAR(testing::area(out), testing::area(mesh), 1e-15);
  // The quad's centre is (0.5, 0.5); the triangle's is (4/3, 0.5).
  EXPECT_EQ(out.vertices[11], Point3(0.5, 0.5, 0));
  EXPECT_NEAR((out.vertices[12] - Point3(4.0 / 3, 0.5, 0)).norm(), 0.0, 1e-15);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out.quad_sources[k], (std::array<int32_t, 2>{0, 1}));
  for (int k = 4; k < 7; ++k) EXPECT_EQ(out.quad_sources[k], (std::array<int32_t, 2>{2, kNone}));
  // The midpoint of the shared edge 1–2 is one vertex, used by both sides: the edge is interior.
  const EdgeTopology topo = build_edge_topology(out.vertices.size(), out.quads, out.triangles);
  size_t boundary_edges = 0;
  for (uint8_t c : topo.edge_face_count) boundary_edges += c == 1;
  EXPECT_EQ(boundary_edges, 2u * 5u);  // the 5 outer edges, each halved
}

TEST(Split, ConformingValidAndAreaPreservingOnIrregularMeshes) {
  for (const auto& [name, mesh] : testing::irregular_meshes()) {
    ConvertOptions options;
    const ConvertResult dominant = convert(mesh, options);
    ASSERT_TRUE(dominant.status.is_ok()) << name << ": " << dominant.status.message();
    const QuadMesh out = split_to_all_quads(dominant.mesh);
    EXPECT_EQ(out.quads.size(), 4 * dominant.mesh.quads.size() + 3 * dominant.mesh.triangles.size()) << name;
    EXPECT_NEAR(testing::area(out), testing::area(mesh), 1e-12 * testing::area(mesh)) << name;
    const EdgeTopology before =
        build_edge_topology(dominant.mesh.vertices.size(), dominant.mesh.quads, dominant.mesh.triangles);
    const EdgeTopology after = build_edge_topology(out.vertices.size(), out.quads, out.triangles);
    size_t boundary_before = 0, boundary_after = 0;
    for (uint8_t c : before.edge_face_count) boundary_before += c == 1;
    for (uint8_t c : after.edge_face_count) {
      EXPECT_LE(c, 2) << name;
      boundary_after += c == 1;
    }
    // No hanging node: a T-junction would leave extra one-sided edges inside.
    EXPECT_EQ(boundary_after, 2 * boundary_before) << name;
    for (const auto& q : out.quads) {
      const Quad g = corners(out.vertices, q);
      EXPECT_GT(scaled_jacobian(g), 0.0) << name;
    }
  }
}

TEST(Split, TaggedEdgesAreHalvedAndRegionsCarried) {
  QuadMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0)};
  mesh.quads = {{0, 1, 2, 3}};
  mesh.quad_regions = {5};
  mesh.tagged_edges = {{0, 1, 9}};
  const QuadMesh out = split_to_all_quads(mesh);
  EXPECT_EQ(out.quad_regions, std::vector<int32_t>(4, 5));
  ASSERT_EQ(out.tagged_edges.size(), 2u);
  const Index mid = out.tagged_edges[0].v1;
  EXPECT_EQ(out.vertices[mid], Point3(0.5, 0, 0));
  EXPECT_EQ(out.tagged_edges[1].v0, mid);
  EXPECT_EQ(out.tagged_edges[1].v1, 1u);
  EXPECT_EQ(out.tagged_edges[1].tag, 9);
}

}  // namespace
}  // namespace quadify
