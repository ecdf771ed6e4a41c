// The spatial index of the mesh fields: which triangle contains a point, or is nearest to it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "quadify/mesh.hpp"

namespace quadify {

// The triangle of a mesh containing a point, found through a uniform grid of buckets over the mesh's bounding box
// (about one bucket per triangle). Keeps its own copy of the vertices and triangles; const and thread-safe.
class TriangleLocator {
 public:
  struct Location {
    int32_t triangle = kNone;             // kNone only when the mesh has no triangle
    std::array<double, 3> barycentric{};  // of p, or of the point of `triangle` nearest to p
  };

  TriangleLocator() = default;
  explicit TriangleLocator(const TriMesh& mesh);  // indices in range; degenerate triangles are never found

  // A triangle containing p (on a shared side: either one); else the nearest triangle, with the barycentrics
  // of its point nearest to p (clamped to the triangle).
  Location locate(const Point2& p) const;

  const TriMesh& mesh() const { return mesh_; }

 private:
  TriMesh mesh_;  // vertices and triangles only
  Point2 origin_ = Point2::Zero();
  Point2 inverse_cell_ = Point2::Ones();
  double cell_ = 1;  // the smaller side of a bucket
  int nx_ = 0, ny_ = 0;
  std::vector<uint32_t> bucket_start_;  // nx·ny + 1 offsets into bucket_triangles_
  std::vector<uint32_t> bucket_triangles_;
};

}  // namespace quadify
