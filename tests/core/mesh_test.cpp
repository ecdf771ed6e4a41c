#include "quadify/mesh.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "fixtures.hpp"

namespace quadify {
namespace {

TEST(Adjacency, MatchesThePapersFigureOneExample) {
  // Figure 1(a): t1 = (v1, v2, v3), t2 = (v2, v4, v3), t3 = (v2, v5, v4); ΔT = ((f, t2, f), (t3, f, t1), (f, f, t2)).
  TriMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(0, 1, 0), Point3(1, 1, 0), Point3(2, 0, 0)};
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}, {1, 4, 3}};
  const TriAdjacency adj = build_adjacency(mesh);
  EXPECT_EQ(adj.neighbor[0], (std::array<int32_t, 3>{kNone, 1, kNone}));
  EXPECT_EQ(adj.neighbor[1], (std::array<int32_t, 3>{2, kNone, 0}));
  EXPECT_EQ(adj.neighbor[2], (std::array<int32_t, 3>{kNone, kNone, 1}));
  EXPECT_EQ(adj.topology.edges.size(), 7u);
}

TEST(Adjacency, AgreesWithABruteForceMapOnIrregularMeshes) {
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  // Sides are matched per range of 2^14 vertices, each counting only its own: one mesh with a second, partial
  // range, and one whose vertex count is a whole number of ranges.
  meshes.push_back({"perturbed_130x130", testing::perturbed_grid(130, 130, 0.2, 5)});  // 17161 vertices
  meshes.push_back({"perturbed_127x127", testing::perturbed_grid(127, 127, 0.2, 6)});  // 16384 vertices
  for (const auto& [name, mesh] : meshes) {
    std::map<std::pair<Index, Index>, std::vector<int32_t>> by_edge;  // the second method
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Index a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
        by_edge[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int32_t>(t));
      }
    const TriAdjacency adj = build_adjacency(mesh);
    ASSERT_EQ(adj.topology.edges.size(), by_edge.size()) << name;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const Index a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
        const auto& faces = by_edge[{std::min(a, b), std::max(a, b)}];
        const int32_t expected =
            faces.size() == 2 ? (faces[0] == static_cast<int32_t>(t) ? faces[1] : faces[0]) : kNone;
        EXPECT_EQ(adj.neighbor[t][k], expected) << name << " triangle " << t;
        const int32_t e = adj.topology.edge_of(t, k);
        EXPECT_EQ(adj.topology.edges[e], (std::array<Index, 2>{std::min(a, b), std::max(a, b)}));
        EXPECT_EQ(find_edge(adj.topology, b, a), e);
        // The relation is symmetric: the neighbour's neighbour across the same edge is t.
        if (expected != kNone) {
          const auto& back = adj.neighbor[expected];
          EXPECT_TRUE(back[0] == static_cast<int32_t>(t) || back[1] == static_cast<int32_t>(t) ||
                      back[2] == static_cast<int32_t>(t));
        }
      }
    }
  }
}

TEST(EdgeTopology, MixedMeshBoundary) {
  QuadMesh mesh = testing::structured_quads(3, 2);
  const EdgeTopology topo = build_edge_topology(mesh.vertices.size(), mesh.quads, mesh.triangles);
  EXPECT_EQ(topo.edges.size(), 3u * 3 + 4u * 2);  // horizontal + vertical edges
  const auto boundary = boundary_vertices(mesh.vertices.size(), topo);
  size_t count = 0;
  for (uint8_t b : boundary) count += b;
  EXPECT_EQ(count, 12u - 2u);  // all 12 nodes but the two interior ones
  EXPECT_EQ(find_edge(topo, 0, 5), kNone);
}

}  // namespace
}  // namespace quadify
