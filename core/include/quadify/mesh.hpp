// Triangle meshes in space (a planar mesh: every z the same), the quad-dominant meshes made from them, and their
// edge connectivity.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/status.hpp"

namespace quadify {

using Index = uint32_t;
constexpr int32_t kNone = -1;

// A boundary or interior edge the user tags (a CAE edge set); pairing never removes it.
struct TaggedEdge {
  Index v0 = 0, v1 = 0;
  int32_t tag = 0;
};
// The tag of a surface's feature edges (its triangles' normals differ by more than max_dihedral_deg), which the
// pipeline adds to the tagged edges: a positive tag, so that every format can carry it.
constexpr int32_t kFeatureEdgeTag = 2147483647;

// Where a field's values on a mesh live: one per vertex, or one per triangle.
enum class ValuesAt { kVertex, kTriangle };

// The input: vertices, triangles as vertex-index triples, optional region per triangle, optional tagged edges.
struct TriMesh {
  std::vector<Point3> vertices;  // a planar stage reads (x, y) only (xy())
  std::vector<std::array<Index, 3>> triangles;
  std::vector<int32_t> regions;          // empty, or one id per triangle
  std::vector<TaggedEdge> tagged_edges;  // constrained edges, kept in the output
};

// The output: quads (counter-clockwise), leftover triangles, and where each element came from.
// A quad made by pairing is cut by its diagonal q1–q3 into its two source triangles, (q0, q1, q3) and
// (q1, q2, q3): the side they shared. (Quads of the all-quad split have no source triangles of their own.)
struct QuadMesh {
  std::vector<Point3> vertices;
  std::vector<std::array<Index, 4>> quads;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<std::array<int32_t, 2>> quad_sources;  // input triangles of each quad (second kNone if one)
  std::vector<int32_t> triangle_sources;             // input triangle of each leftover triangle
  std::vector<int32_t> quad_regions;                 // empty, or region id per quad
  std::vector<int32_t> triangle_regions;             // empty, or region id per triangle
  std::vector<TaggedEdge> tagged_edges;              // tagged edges of the output (split ones halved)
};

// Undirected edges of a mesh of triangles and/or quads, numbered once each.
// Faces are numbered as given (in a QuadMesh: the quads, then the triangles).
struct EdgeTopology {
  std::vector<std::array<Index, 2>> edges;         // (smaller vertex, larger vertex)
  std::vector<std::array<int32_t, 2>> edge_faces;  // the first two faces on the edge, kNone where absent
  std::vector<uint8_t> edge_face_count;            // how many faces use the edge (> 2: non-manifold)
  std::vector<int32_t> side_edge;                  // [face·4 + k]: edge from corner k to corner k + 1

  int32_t edge_of(size_t face, int side) const { return side_edge[face * 4 + side]; }
};

// Triangle adjacency ΔT of the paper: neighbor[t][k] is the triangle across side (k, k+1), or kNone
// (a boundary side, or a non-manifold one, which validation rejects).
struct TriAdjacency {
  std::vector<std::array<int32_t, 3>> neighbor;
  EdgeTopology topology;
};

// Builds the adjacency in O(n) from edges bucketed by their smaller vertex. Assumes validated input (indices in
// range). Runs on up to `threads` threads (0: all cores); the result does not depend on it.
TriAdjacency build_adjacency(const TriMesh& mesh, int threads = 0);

// What build_adjacency(mesh) gives, from `before`, the adjacency of the mesh as it was before the triangles in the
// slots `changed` changed (the same vertices and triangle count, every other triangle as it was, a manifold mesh
// before and after: validated, then flipped): the edges that only changed triangles had are dropped, theirs added,
// and every other record moved to its edge's new id, in plain passes instead of matching every side again.
// `before` is taken by value: moved in, its neighbours are patched where they are.
TriAdjacency patch_adjacency(const TriMesh& mesh, TriAdjacency before, std::span<const Index> changed, int threads = 0);

// Edges of a mixed mesh; faces are the quads followed by the triangles. Threads as for build_adjacency.
EdgeTopology build_edge_topology(size_t vertex_count, const std::vector<std::array<Index, 4>>& quads,
                                 const std::vector<std::array<Index, 3>>& triangles, int threads = 0);

// The id of edge {a, b}, or kNone (binary search: edges are sorted by (smaller, larger) vertex).
int32_t find_edge(const EdgeTopology& topology, Index a, Index b);

// Per-vertex flag: on an edge used by exactly one face.
std::vector<uint8_t> boundary_vertices(size_t vertex_count, const EdgeTopology& topology);

}  // namespace quadify
