// Internal: a mesh's vertices and triangles renumbered along a Z (Morton) curve, so that the elements a stage
// visits one after another, and the neighbours it reads, sit close in memory. gmsh numbers a Delaunay mesh in no
// spatial order (the median index gap between neighbouring triangles is 156k at 1M): in file order nearly every
// step from a triangle to its neighbours or its vertices misses the cache.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "quadify/mesh.hpp"

namespace quadify::detail {

// A permutation of elements: new element i is input element input[i], and rank[input[i]] == i.
struct Renumbering {
  std::vector<Index> input;
  std::vector<Index> rank;
};

struct SpatialOrder {
  Renumbering vertices, triangles;
};

// From this many triangles convert() runs a planar mesh in spatial order, and repair sorts a mesh not in it into it
// (RepairLimits::sort_from_triangles). Below, the mesh sits in the caches whatever its numbering, and ordering it and
// putting the result back cost more than the order saves (docs/PERFORMANCE.md, small12d: on gmsh squares in gmsh's
// numbering the conversion took 17 % less CPU without the order at 2k triangles, 6 % at 8k, 4 % at 33k; 4 % more at
// 132k).
constexpr size_t kMinTrianglesInSpatialOrder = size_t{1} << 15;

// The 2D Morton (Z-order) code of (x, y): the low 32 bits of x in the even bits, of y in the odd ones.
uint64_t morton_code(uint64_t x, uint64_t y);

// Whether the mesh can be put in spatial order before validation: it has vertices and triangles, every index is
// in range and every coordinate finite (validation names the faults of any other mesh, in the input's numbering).
bool can_order(const TriMesh& mesh, int threads);

// Triangles in Z order of their centroids, ties in input order; vertices in the order those triangles first use
// them (then the unused ones, in input order). Coordinates are taken in the mesh's own frame (its mean plane, and
// the directions to its farthest vertices: a rigidly moved copy has the same order) and quantized to 2^16 cubic
// cells along the box's longest side; a triangle's centroid is the mean of its quantized corners. The triangles'
// order does not depend on how their corners are listed or oriented, nor on the input's numbering except among
// ties. Expects can_order(mesh).
SpatialOrder spatial_order(const TriMesh& mesh, int threads);
// The triangles alone, as spatial_order orders them (repair's searches, on a mesh not already in that order);
// the same order of any mesh whose triangles and coordinates are the same.
std::vector<Index> triangle_order(const TriMesh& mesh, int threads);
// The Z code triangle_order sorts by, one triangle at a time: triangle_order is the triangles by (code, index).
// For a pass that orders only the few triangles it reaches (repair's search near greedy's leftovers).
class TriangleCodes {
 public:
  TriangleCodes(const TriMesh& mesh, int threads);  // the mesh's frame and box (a vertex's cell is found on demand)
  ~TriangleCodes();
  uint64_t operator()(Index t) const;

 private:
  struct Grid;
  const TriMesh& mesh_;
  std::unique_ptr<const Grid> grid_;
};

// The mesh in that order: triangles by new vertex ids, regions and tagged edges carried along (the tagged edges
// keep their own order).
TriMesh renumbered(const TriMesh& mesh, const SpatialOrder& order, int threads);
// The triangles of `mesh` (in spatial order) put back in the input's numbering, corners as they are.
std::vector<std::array<Index, 3>> input_triangles(const TriMesh& mesh, const SpatialOrder& order, int threads);

// A QuadMesh assembled on the renumbered mesh, in the input's numbering: corners are input vertices, sources input
// triangles, quads in order of their first source and leftover triangles in order of theirs (as assemble()
// numbers them on the input). `vertices` and `tagged_edges` are the input's. quad_position[q] is the new index of
// quad q of `ordered`.
QuadMesh to_input_numbering(const QuadMesh& ordered, const SpatialOrder& order, std::vector<Point3> vertices,
                            std::vector<TaggedEdge> tagged_edges, int threads, std::vector<uint32_t>& quad_position);

}  // namespace quadify::detail
