// Planar triangle meshes, the quad-dominant meshes made from them, and their edge connectivity.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "quadify/status.hpp"

namespace quadify {

using Point = Eigen::Vector2d;  // the core is planar; a 3D surface variant would add a normal per element
using Index = uint32_t;
constexpr int32_t kNone = -1;

// A boundary or interior edge the user tags (a CAE edge set); pairing never removes it.
struct TaggedEdge {
  Index v0 = 0, v1 = 0;
  int32_t tag = 0;
};

// The input: vertices, triangles as vertex-index triples, optional region per triangle, optional tagged edges.
struct TriMesh {
  std::vector<Point> vertices;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<int32_t> regions;         // empty, or one id per triangle
  std::vector<TaggedEdge> tagged_edges; // constrained edges, kept in the output
};

// The output: quads (counter-clockwise), leftover triangles, and where each element came from.
struct QuadMesh {
  std::vector<Point> vertices;
  std::vector<std::array<Index, 4>> quads;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<std::array<int32_t, 2>> quad_sources;  // input triangles of each quad (second kNone if one)
  std::vector<int32_t> triangle_sources;             // input triangle of each leftover triangle
  std::vector<int32_t> quad_regions;                 // empty, or region id per quad
  std::vector<int32_t> triangle_regions;             // empty, or region id per triangle
  std::vector<TaggedEdge> tagged_edges;              // tagged edges of the output (split ones halved)
};

// Undirected edges of a mesh of triangles and/or quads, numbered once each.
// face_edges[f][k] is the edge from corner k to corner k+1 of face f (quads after triangles in a QuadMesh).
struct EdgeTopology {
  std::vector<std::array<Index, 2>> edges;  // (smaller vertex, larger vertex)
  std::vector<std::array<int32_t, 2>> edge_faces;  // up to two faces per edge, kNone where absent
  std::vector<uint8_t> edge_face_count;            // how many faces use the edge (>2 is non-manifold)
};

// Triangle adjacency ΔT of the paper: neighbour[t][k] is the triangle across edge (k, k+1), or kNone.
struct TriAdjacency {
  std::vector<std::array<int32_t, 3>> neighbor;
  std::vector<std::array<Index, 3>> edge_of;  // edge id of each triangle side, into `topology.edges`
  EdgeTopology topology;
};

// Builds the adjacency in O(n) from edges bucketed by their smaller vertex. Assumes validated input.
TriAdjacency build_adjacency(const TriMesh& mesh);

// Edges of a mixed mesh; faces are the quads followed by the triangles.
EdgeTopology build_edge_topology(size_t vertex_count, const std::vector<std::array<Index, 4>>& quads,
                                 const std::vector<std::array<Index, 3>>& triangles);

// Per-vertex flag: on an edge used by exactly one face.
std::vector<uint8_t> boundary_vertices(size_t vertex_count, const EdgeTopology& topology);

}  // namespace quadify
