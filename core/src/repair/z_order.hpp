// Internal to repair: triangles renumbered along a Z (Morton) curve, so that neighbours sit close in memory.
#pragma once

#include <vector>

#include "quadify/mesh.hpp"

namespace quadify::repair_detail {

// The triangles in Z (Morton) order of their centroids: new index i is old triangle order[i]. The searches jump
// from a triangle to its neighbours, and gmsh numbers a Delaunay mesh's triangles in no spatial order (the median
// index gap between neighbours is 156k on a 1M mesh), so in file order nearly every step misses the cache; in Z
// order neighbours are mostly close (repair ran 4× faster at 1M triangles).
std::vector<Index> z_order(const TriMesh& mesh, int threads);

}  // namespace quadify::repair_detail
